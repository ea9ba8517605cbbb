# Nothing but comments.
# expect: 1 "#"
