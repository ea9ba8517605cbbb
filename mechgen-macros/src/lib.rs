//! `mechanism!("path/to/file.yaml")` expands to the same module the build.rs
//! facade writes. Like `include_str!`, the path is relative to the source file
//! that invokes the macro (to `CARGO_MANIFEST_DIR` where the compiler does not
//! say which file that is). Front-end errors become compile errors whose
//! message carries `file:line:column`.
//!
//! ```ignore
//! mechgen_macros::mechanism!("../mechanisms/four_bar.yaml");
//! let q = four_bar::home::<f64>();
//! ```
//!
//! The generator's settings follow the path as `name = "value"` pairs:
//! `runtime_path`, `visibility` and `functions` (comma-separated), e.g.
//! `mechanism!("four_bar.yaml", visibility = "pub(crate)", functions = "task_pose")`.

use proc_macro::TokenStream;
use quote::quote;
use syn::parse::{Parse, ParseStream};
use syn::{parse_macro_input, Ident, LitStr, Token};

/// The macro's arguments: the file, then settings.
struct Args {
    file: LitStr,
    settings: mechgen::Settings,
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Args> {
        let file: LitStr = input.parse()?;
        let mut settings = mechgen::Settings::new();
        while !input.is_empty() {
            input.parse::<Token![,]>()?;
            if input.is_empty() {
                break;
            }
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            let value: LitStr = input.parse()?;
            settings = match key.to_string().as_str() {
                "runtime_path" => settings.runtime_path(&value.value()),
                "visibility" => settings.visibility(&value.value()),
                "functions" => settings.functions(
                    value
                        .value()
                        .split(',')
                        .map(|f| f.trim().to_string())
                        .filter(|f| !f.is_empty()),
                ),
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!("unknown setting `{other}`: the settings are runtime_path, visibility and functions"),
                    ))
                }
            };
        }
        Ok(Args { file, settings })
    }
}

#[proc_macro]
pub fn mechanism(input: TokenStream) -> TokenStream {
    let args = parse_macro_input!(input as Args);
    match expand(&args.file, &args.settings) {
        Ok(tokens) => tokens.into(),
        Err(message) => syn::Error::new(args.file.span(), message)
            .to_compile_error()
            .into(),
    }
}

fn expand(lit: &LitStr, settings: &mechgen::Settings) -> Result<proc_macro2::TokenStream, String> {
    let rel = lit.value();
    let base = match proc_macro::Span::call_site().local_file() {
        Some(file) => file.parent().map(|d| d.to_path_buf()).unwrap_or_default(),
        None => std::env::var("CARGO_MANIFEST_DIR")
            .map(std::path::PathBuf::from)
            .map_err(|_| {
                "CARGO_MANIFEST_DIR is not set: mechanism! runs under cargo".to_string()
            })?,
    };
    let path = base.join(&rel);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        format!("{rel}: cannot read the mechanism file ({e}); the path is relative to the file that invokes mechanism!")
    })?;
    // The compiler prints its own `error: ` before the message.
    let parsed = mechgen::mobile::parse_file(&rel, &text).map_err(|d| {
        let text = d.to_string();
        text.strip_prefix("error: ")
            .map(str::to_string)
            .unwrap_or(text)
    })?;
    let module = match parsed {
        mechgen::mobile::Parsed::Mechanism(m) => mechgen::generate_tokens(&m, settings),
        // A wheeled robot (paper Sec. 5): its own module; the settings
        // apply to holonomic mechanisms only.
        mechgen::mobile::Parsed::Mobile(r) => mechgen::mobile::generate_mobile_tokens(&r),
    }
    .map_err(|e| format!("{rel}: {e}"))?;
    // include_str! resolves relative paths against the invoking file: give it
    // an absolute one (it only reaches the compiler, never the output).
    let tracked = std::fs::canonicalize(&path)
        .unwrap_or(path)
        .to_string_lossy()
        .into_owned();
    Ok(quote! {
        // Rebuild when the file changes.
        const _: &str = include_str!(#tracked);
        #module
    })
}
