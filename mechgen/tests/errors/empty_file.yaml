# Nothing but comments.
# expect: 1:1
