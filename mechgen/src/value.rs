//! Numbers typed outside a file, such as `mechgen eval --set theta1=pi/4`:
//! an expression of the format's language (`pi/2`, `deg(30)`, `l1 / 2` with
//! the file's scalar parameters), read by the front end's expression reader.

use crate::frontend::expr::{self, Env, ParamSlot, ParamValue};
use crate::model::{Expr, Mechanism, Parameter};

pub use crate::frontend::suggest::did_you_mean;

/// Why a typed value is not a number: the characters at `offset` (0-based,
/// `len` long) in the text, what is wrong, and what to do.
#[derive(Clone, Debug, PartialEq)]
pub struct ValueError {
    /// 0-based character offset of the problem in the text.
    pub offset: usize,
    /// Length in characters of the problem (at least 1).
    pub len: usize,
    /// What is wrong.
    pub message: String,
    /// What to do about it.
    pub hint: Option<String>,
}

/// The value of `text`, an expression over the scalar parameters of `m`
/// (their values as the file gives them). NaN if it names a runtime quantity.
pub fn read_value(m: &Mechanism, text: &str) -> Result<f64, ValueError> {
    read_value_over(&m.parameters, text)
}

/// The value of `text`, an expression over `parameters` (none for a wheeled
/// robot without an arm: numbers, `pi`, `deg(…)`).
pub fn read_value_over(parameters: &[Parameter], text: &str) -> Result<f64, ValueError> {
    let slots: Vec<ParamSlot> = parameters
        .iter()
        .map(|p| ParamSlot {
            name: p.name.clone(),
            value: Some(ParamValue::Scalar(Expr::Num(p.value))),
            line: p.span.line,
        })
        .collect();
    let deps = vec![Vec::new(); slots.len()];
    let env = Env {
        params: &slots,
        visible: slots.len(),
        deps: &deps,
        var: None,
        defaults: &[],
    };
    match expr::read(text, &env) {
        Ok(e) => Ok(e.as_const().unwrap_or(f64::NAN)),
        Err(errors) => Err(match errors.into_iter().next() {
            Some(e) => ValueError {
                offset: e.offset,
                len: e.len,
                message: e.message,
                hint: e.hint,
            },
            None => ValueError {
                offset: 0,
                len: text.chars().count().max(1),
                message: "not a number".to_string(),
                hint: None,
            },
        }),
    }
}
