//! What a user may choose about the generated module, taken alike by
//! [`generate_with`](super::generate_with), [`Builder`](super::Builder) and
//! the proc macro: the path of the runtime crate (as prost-build's
//! `prost_path`), the module's visibility, which functions to emit, and how
//! sines and cosines are computed ([`Trig`]).

use super::Trig;
use proc_macro2::{TokenStream, TokenTree};
use std::collections::BTreeSet;

/// Generator settings; [`Settings::default`] is what the README describes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Settings {
    runtime_path: String,
    visibility: String,
    functions: Option<BTreeSet<String>>,
    /// How the generated code computes sines and cosines.
    pub(crate) trig: Trig,
    /// J̄ of L-leg platforms by the per-leg Schur complement
    /// (`platform_schur.rs`) where it is cheaper, and their Newton step and
    /// branch invariant by the legs (`platform_newton.rs`).
    pub(crate) per_leg_schur: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            runtime_path: "::mechgen_runtime".into(),
            visibility: "pub".into(),
            functions: None,
            trig: Trig::default(),
            per_leg_schur: true,
        }
    }
}

/// A setting that is not valid Rust where it goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SettingsError(pub String);

impl std::fmt::Display for SettingsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SettingsError {}

impl Settings {
    /// The settings of the README: `pub mod NAME`, runtime at `::mechgen_runtime`,
    /// every function.
    pub fn new() -> Settings {
        Settings::default()
    }

    /// Where generated code finds the runtime, e.g. `crate::rt` when the
    /// controller re-exports it (default `::mechgen_runtime`).
    pub fn runtime_path(mut self, path: &str) -> Settings {
        self.runtime_path = path.to_string();
        self
    }

    /// The visibility of the generated module: `pub` (default), `pub(crate)`,
    /// or `` (private).
    pub fn visibility(mut self, vis: &str) -> Settings {
        self.visibility = vis.to_string();
        self
    }

    /// Emit only these functions and the functions they call (the constants,
    /// types and joint indices are always emitted; `Model`, which calls most
    /// functions, only when all it calls is emitted).
    pub fn functions<I, S>(mut self, names: I) -> Settings
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        self.functions = Some(names.into_iter().map(Into::into).collect());
        self
    }

    /// How generated code computes sines and cosines: batched through the
    /// runtime's kernel (default) or one libm call per angle.
    pub fn trig(mut self, trig: Trig) -> Settings {
        self.trig = trig;
        self
    }

    /// Whether J̄ of an L-leg platform may use the per-leg Schur complement
    /// through the platform twist (default, where it needs fewer operations),
    /// and its `solve_closure` the Newton step and det J_cp branch invariant
    /// by the legs (square platforms), or always the structured elimination
    /// of J_cp and the dense determinant (for comparison).
    pub fn per_leg_schur(mut self, on: bool) -> Settings {
        self.per_leg_schur = on;
        self
    }

    /// The runtime path as tokens.
    pub(crate) fn runtime_tokens(&self) -> Result<TokenStream, SettingsError> {
        let path: syn::Path = syn::parse_str(&self.runtime_path).map_err(|e| {
            SettingsError(format!(
                "runtime_path `{}` is not a Rust path: {e}",
                self.runtime_path
            ))
        })?;
        Ok(quote::quote! { #path })
    }

    /// Applies the settings to a generated file.
    pub(crate) fn apply(&self, file: &mut syn::File) -> Result<(), SettingsError> {
        let vis: syn::Visibility = syn::parse_str(&self.visibility).map_err(|e| {
            SettingsError(format!(
                "visibility `{}` is not a Rust visibility: {e}",
                self.visibility
            ))
        })?;
        for item in &mut file.items {
            if let syn::Item::Mod(module) = item {
                module.vis = vis.clone();
                if let (Some(keep), Some((_, items))) = (&self.functions, &mut module.content) {
                    select_functions(items, keep)?;
                }
            }
        }
        Ok(())
    }
}

/// Rewrites every `::mechgen_runtime` path prefix of `tokens` to `runtime`:
/// the emitters write the canonical path, the setting changes it once.
pub(crate) fn with_runtime_path(tokens: TokenStream, runtime: &TokenStream) -> TokenStream {
    let mut out = Vec::new();
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    let mut i = 0;
    while i < trees.len() {
        let is_prefix = matches!(
            (&trees[i], trees.get(i + 1), trees.get(i + 2)),
            (TokenTree::Punct(a), Some(TokenTree::Punct(b)), Some(TokenTree::Ident(id)))
                if a.as_char() == ':' && b.as_char() == ':' && id == "mechgen_runtime"
                    // not the tail of a longer path such as `x::mechgen_runtime`
                    && !matches!(out.last(), Some(TokenTree::Ident(p)) if !is_keyword(p))
        );
        if is_prefix {
            out.extend(runtime.clone());
            i += 3;
            continue;
        }
        match &trees[i] {
            TokenTree::Group(g) => {
                let mut ng =
                    proc_macro2::Group::new(g.delimiter(), with_runtime_path(g.stream(), runtime));
                ng.set_span(g.span());
                out.push(TokenTree::Group(ng));
            }
            t => out.push(t.clone()),
        }
        i += 1;
    }
    out.into_iter().collect()
}

/// Keywords that may stand before a path (`use ::x`, `for ::x::T`, `dyn ::x::T`).
fn is_keyword(id: &proc_macro2::Ident) -> bool {
    [
        "use", "for", "impl", "dyn", "as", "in", "return", "mut", "pub", "where", "let", "const",
        "static", "type",
    ]
    .iter()
    .any(|k| id == k)
}

/// Keeps the functions in `keep`, and transitively those they call; drops the
/// others, and every `impl`/item that would call a dropped function.
fn select_functions(
    items: &mut Vec<syn::Item>,
    keep: &BTreeSet<String>,
) -> Result<(), SettingsError> {
    let fns: BTreeSet<String> = items
        .iter()
        .filter_map(|i| match i {
            syn::Item::Fn(f) => Some(f.sig.ident.to_string()),
            _ => None,
        })
        .collect();
    if let Some(unknown) = keep.iter().find(|k| !fns.contains(*k)) {
        return Err(SettingsError(format!(
            "functions: no generated function `{unknown}`; the functions are {}",
            fns.iter().cloned().collect::<Vec<_>>().join(", ")
        )));
    }
    let calls = |item: &syn::Item| -> BTreeSet<String> {
        let mut found = BTreeSet::new();
        idents(quote::quote! { #item }, &fns, &mut found);
        found
    };
    let mut kept = keep.clone();
    loop {
        let before = kept.len();
        for item in items.iter() {
            if let syn::Item::Fn(f) = item {
                if kept.contains(&f.sig.ident.to_string()) {
                    kept.extend(calls(item));
                }
            }
        }
        if kept.len() == before {
            break;
        }
    }
    let dropped_types: BTreeSet<String> = items
        .iter()
        .filter_map(|item| match item {
            syn::Item::Impl(i) if !calls(item).is_subset(&kept) => match &*i.self_ty {
                syn::Type::Path(p) => p.path.segments.first().map(|s| s.ident.to_string()),
                _ => None,
            },
            _ => None,
        })
        .collect();
    items.retain(|item| match item {
        syn::Item::Fn(f) => kept.contains(&f.sig.ident.to_string()),
        syn::Item::Impl(_) => calls(item).is_subset(&kept),
        syn::Item::Struct(s) => !dropped_types.contains(&s.ident.to_string()),
        _ => true,
    });
    Ok(())
}

fn idents(tokens: TokenStream, names: &BTreeSet<String>, found: &mut BTreeSet<String>) {
    for t in tokens {
        match t {
            TokenTree::Ident(id) => {
                let s = id.to_string();
                if names.contains(&s) {
                    found.insert(s);
                }
            }
            TokenTree::Group(g) => idents(g.stream(), names, found),
            _ => {}
        }
    }
}
