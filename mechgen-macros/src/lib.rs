//! `mechanism!("path/to/file.yaml")` expands to the same module the build.rs
//! facade writes. The path is relative to the crate's `CARGO_MANIFEST_DIR`.
//! Front-end errors become compile errors whose message carries
//! `file:line:column`.
//!
//! ```ignore
//! mechgen_macros::mechanism!("mechanisms/four_bar.yaml");
//! let q = four_bar::home::<f64>();
//! ```

use proc_macro::TokenStream;
use quote::quote;
use syn::{parse_macro_input, LitStr};

#[proc_macro]
pub fn mechanism(input: TokenStream) -> TokenStream {
    let lit = parse_macro_input!(input as LitStr);
    match expand(&lit) {
        Ok(tokens) => tokens.into(),
        Err(message) => syn::Error::new(lit.span(), message)
            .to_compile_error()
            .into(),
    }
}

fn expand(lit: &LitStr) -> Result<proc_macro2::TokenStream, String> {
    let rel = lit.value();
    let base = std::env::var("CARGO_MANIFEST_DIR")
        .map_err(|_| "CARGO_MANIFEST_DIR is not set: mechanism! runs under cargo".to_string())?;
    let path = std::path::Path::new(&base).join(&rel);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("{rel}: cannot read {}: {e}", path.display()))?;
    let m = mechgen::frontend::parse_mechanism(&rel, &text).map_err(|d| d.to_string())?;
    let generated = mechgen::generate(&m).map_err(|e| format!("{rel}: {e}"))?;
    let module: proc_macro2::TokenStream = generated
        .source
        .parse()
        .map_err(|e| format!("internal error: generated code does not tokenize: {e}"))?;
    let tracked = path.to_string_lossy().into_owned();
    Ok(quote! {
        // Rebuild when the file changes.
        const _: &str = include_str!(#tracked);
        #module
    })
}
