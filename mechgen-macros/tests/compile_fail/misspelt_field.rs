mechgen_macros::mechanism!("misspelt_field.yaml");

fn main() {}
