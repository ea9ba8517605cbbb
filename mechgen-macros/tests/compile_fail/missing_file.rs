mechgen_macros::mechanism!("no_such_file.yaml");

fn main() {}
