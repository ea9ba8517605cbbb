//! Expressions for numbers of the format (`l0 / 2`, `deg(15)`, `b[i]`), once
//! parsed and resolved. Compile-time parameters stay named ([`Expr::Named`],
//! with their value) so that the generated code can refer to them as constants.

/// The functions of the expression language (mechanism-format.md, `parameters`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    /// `sqrt(x)`.
    Sqrt,
    /// `sin(x)`.
    Sin,
    /// `cos(x)`.
    Cos,
    /// `tan(x)`.
    Tan,
    /// `asin(x)`.
    Asin,
    /// `acos(x)`.
    Acos,
    /// `atan2(y, x)`.
    Atan2,
    /// `deg(x)`: degrees to radians.
    Deg,
}

impl Func {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan2 => "atan2",
            Func::Deg => "deg",
        }
    }

    pub(crate) fn arity(self) -> usize {
        match self {
            Func::Atan2 => 2,
            _ => 1,
        }
    }

    pub(crate) fn apply(self, args: &[f64]) -> f64 {
        match self {
            Func::Sqrt => args[0].sqrt(),
            Func::Sin => args[0].sin(),
            Func::Cos => args[0].cos(),
            Func::Tan => args[0].tan(),
            Func::Asin => args[0].asin(),
            Func::Acos => args[0].acos(),
            Func::Atan2 => args[0].atan2(args[1]),
            Func::Deg => args[0].to_radians(),
        }
    }
}

/// A binary operator of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
    /// `a ^ b`.
    Pow,
}

impl BinOp {
    pub(crate) fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            BinOp::Add => a + b,
            BinOp::Sub => a - b,
            BinOp::Mul => a * b,
            BinOp::Div => a / b,
            BinOp::Pow => a.powf(b),
        }
    }
}

/// A resolved expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A number.
    Num(f64),
    /// A runtime parameter, by index into `Mechanism::parameters`.
    Param(usize),
    /// A compile-time parameter (or one element of a list parameter), by index
    /// into `Mechanism::parameters`, with its value.
    Named(usize, f64),
    /// `-a`.
    Neg(Box<Expr>),
    /// `a op b`.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// A function call.
    Call(Func, Vec<Expr>),
}

impl Expr {
    /// The value, with runtime parameters at `params[i]` (NaN for a missing
    /// parameter or a call with the wrong number of arguments).
    pub fn eval(&self, params: &[f64]) -> f64 {
        match self {
            Expr::Num(v) | Expr::Named(_, v) => *v,
            Expr::Param(i) => params.get(*i).copied().unwrap_or(f64::NAN),
            Expr::Neg(a) => -a.eval(params),
            Expr::Bin(op, a, b) => op.apply(a.eval(params), b.eval(params)),
            Expr::Call(f, args) => {
                let vals: Vec<f64> = args.iter().map(|a| a.eval(params)).collect();
                if vals.len() == f.arity() {
                    f.apply(&vals)
                } else {
                    f64::NAN
                }
            }
        }
    }

    /// The number, when no runtime parameter is involved.
    pub fn as_const(&self) -> Option<f64> {
        (!self.uses_runtime()).then(|| self.eval(&[]))
    }

    /// The same with every compile-time parameter replaced by its value.
    pub fn folded(&self) -> Expr {
        match self {
            Expr::Num(_) | Expr::Param(_) => self.clone(),
            Expr::Named(_, v) => Expr::Num(*v),
            Expr::Neg(a) => Expr::Neg(Box::new(a.folded())),
            Expr::Bin(op, a, b) => Expr::Bin(*op, Box::new(a.folded()), Box::new(b.folded())),
            Expr::Call(f, args) => Expr::Call(*f, args.iter().map(Expr::folded).collect()),
        }
    }

    /// Whether a runtime parameter occurs in it.
    pub fn uses_runtime(&self) -> bool {
        match self {
            Expr::Num(_) | Expr::Named(..) => false,
            Expr::Param(_) => true,
            Expr::Neg(a) => a.uses_runtime(),
            Expr::Bin(_, a, b) => a.uses_runtime() || b.uses_runtime(),
            Expr::Call(_, args) => args.iter().any(Expr::uses_runtime),
        }
    }

    /// The compile-time parameters it names (indices into
    /// `Mechanism::parameters`), in order of first occurrence.
    pub fn named(&self, out: &mut Vec<usize>) {
        match self {
            Expr::Num(_) | Expr::Param(_) => {}
            Expr::Named(i, _) => {
                if !out.contains(i) {
                    out.push(*i);
                }
            }
            Expr::Neg(a) => a.named(out),
            Expr::Bin(_, a, b) => {
                a.named(out);
                b.named(out);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.named(out)),
        }
    }
}
