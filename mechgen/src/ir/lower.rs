//! Lowering of the format's expressions ([`Expr`]) into graph nodes.
//! Literals are numbers, compile-time parameters named constants, runtime
//! parameters symbolic.

use super::graph::{Graph, Id};
use crate::model::expr::{BinOp, Expr, Func};

/// An expression the IR cannot represent (only possible with runtime parameters).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LowerError(pub String);

pub fn lower_expr(g: &mut Graph, e: &Expr) -> Result<Id, LowerError> {
    Ok(match e {
        Expr::Num(v) => g.constant(*v),
        Expr::Param(i) => g.param(*i),
        Expr::Named(i, v) => g.named_param(*i, *v),
        Expr::Neg(a) => {
            let a = lower_expr(g, a)?;
            g.neg(a)
        }
        Expr::Bin(op, a, b) => {
            let (a, b) = (lower_expr(g, a)?, lower_expr(g, b)?);
            match op {
                BinOp::Add => g.add(a, b),
                BinOp::Sub => g.sub(a, b),
                BinOp::Mul => g.mul(a, b),
                BinOp::Div => g.div(a, b),
                BinOp::Pow => power(g, a, b)?,
            }
        }
        Expr::Call(f, args) => {
            let args = args
                .iter()
                .map(|a| lower_expr(g, a))
                .collect::<Result<Vec<_>, _>>()?;
            call(g, *f, &args)
        }
    })
}

fn power(g: &mut Graph, a: Id, b: Id) -> Result<Id, LowerError> {
    if let (Some(x), Some(y)) = (g.value(a), g.value(b)) {
        return Ok(g.constant(x.powf(y)));
    }
    if let (Some(x), Some(y)) = (g.const_value(a), g.const_value(b)) {
        // a named constant to a power: exp(y ln x) has no node; its value as
        // a literal when the exponent is not a small whole number
        if !(y.fract() == 0.0 && (0.0..=16.0).contains(&y) || y == 0.5) {
            return Ok(g.constant(x.powf(y)));
        }
    }
    match g.value(b) {
        Some(0.5) => Ok(g.sqrt(a)),
        Some(y) if y.fract() == 0.0 && (0.0..=16.0).contains(&y) => {
            let mut acc = g.one();
            for _ in 0..(y as usize) {
                acc = g.mul(acc, a);
            }
            Ok(acc)
        }
        _ => Err(LowerError(
            "a runtime parameter can only be raised to a constant whole power from 0 to 16, or to 0.5"
                .into(),
        )),
    }
}

fn call(g: &mut Graph, f: Func, args: &[Id]) -> Id {
    let x = args[0];
    match f {
        Func::Sqrt => g.sqrt(x),
        Func::Sin => g.sin(x),
        Func::Cos => g.cos(x),
        Func::Tan => {
            let (s, c) = (g.sin(x), g.cos(x));
            g.div(s, c)
        }
        Func::Asin | Func::Acos => {
            // asin x = atan2(x, √(1−x²)), acos x = atan2(√(1−x²), x).
            let one = g.one();
            let xx = g.mul(x, x);
            let d = g.sub(one, xx);
            let root = g.sqrt(d);
            if f == Func::Asin {
                g.atan2(x, root)
            } else {
                g.atan2(root, x)
            }
        }
        Func::Atan2 => g.atan2(x, args[1]),
        Func::Deg => {
            let k = g.constant(std::f64::consts::PI / 180.0);
            g.mul(x, k)
        }
    }
}
