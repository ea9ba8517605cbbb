//! `parameters:`: named numbers, expressions of the parameters above them, list
//! parameters (`b: [deg(-15), deg(15)]`, read as `b[i]`) and runtime parameters
//! (`k: { value: 1.2, runtime: true }`).

use crate::model::{Expr, Parameter};

use super::expr::{self, Ast, Env, ParamSlot, ParamValue};
use super::fields::{check_name, Ctx};
use super::yaml::{Node, NodeKind};

enum Def<'n> {
    Scalar(&'n Node, Option<Ast>),
    List(Vec<(&'n Node, Option<Ast>)>),
    /// `{ value: ..., runtime: ... }`
    Runtime(&'n Node, Option<Ast>, bool),
    Invalid,
}

fn parse_ast(ctx: &mut Ctx, node: &Node, what: &str) -> Option<Ast> {
    let text = ctx.scalar_text(node, what, "a number or an expression")?;
    match expr::parse_expr(&text) {
        Ok(a) => Some(a),
        Err(e) => {
            ctx.expr_errors(node, vec![e]);
            None
        }
    }
}

/// Reads the parameters into `ctx.params` (for expressions) and returns the
/// model's list (every element of a list parameter is one, named `b[1]`, …).
pub fn read_parameters(ctx: &mut Ctx, node: Option<&Node>) -> Vec<Parameter> {
    let mut model = Vec::new();
    let Some(node) = node else { return model };
    if node.is_empty_value() {
        return model;
    }
    let entries = ctx.named_entries(node, "`parameters`");
    let mut defs: Vec<(String, &Node, Def)> = Vec::new();
    for (name, key, value) in entries {
        let what = format!("parameter `{name}`");
        if let Some((_, first, _)) = defs.iter().find(|(n, _, _)| *n == name) {
            let line = first.span.line;
            ctx.err(
                key.span,
                format!("duplicate parameter `{name}`"),
                Some(format!("`{name}` is already defined at line {line}")),
            );
            continue;
        }
        let mut ok = check_name(ctx, &name, key.span, "parameter");
        if ok && expr::is_reserved(&name) {
            ctx.err(
                key.span,
                format!("parameter name `{name}` is reserved"),
                Some("`pi` and the function names (`sqrt`, `sin`, `cos`, `tan`, `asin`, `acos`, `atan2`, `deg`) cannot be parameters".to_string()),
            );
            ok = false;
        }
        let def = match &value.kind {
            NodeKind::Scalar(_) => Def::Scalar(value, parse_ast(ctx, value, &what)),
            NodeKind::Seq(items) => {
                if items.is_empty() {
                    ctx.err(
                        value.span,
                        format!("list parameter `{name}` is empty"),
                        None,
                    );
                    Def::Invalid
                } else {
                    Def::List(
                        items
                            .iter()
                            .map(|it| (it, parse_ast(ctx, it, &what)))
                            .collect(),
                    )
                }
            }
            NodeKind::Map(_) => match ctx.fields(value, &["value", "runtime"], &what) {
                None => Def::Invalid,
                Some(f) => {
                    let runtime = match f.get("runtime") {
                        Some(r) => ctx
                            .boolean(r, &format!("`runtime` of {what}"))
                            .unwrap_or(false),
                        None => false,
                    };
                    match f.get("value") {
                        None => {
                            ctx.err(
                                key.span,
                                format!("{what} has no `value`"),
                                Some(format!("write `{name}: {{ value: 1.0, runtime: true }}`")),
                            );
                            Def::Invalid
                        }
                        Some(v) if v.as_seq().is_some() => {
                            ctx.err(
                                v.span,
                                format!("list parameter `{name}` cannot be a runtime parameter"),
                                Some("runtime parameters are single numbers; define one runtime parameter per element".to_string()),
                            );
                            Def::Invalid
                        }
                        Some(v) => Def::Runtime(v, parse_ast(ctx, v, &what), runtime),
                    }
                }
            },
        };
        let def = if ok { def } else { Def::Invalid };
        defs.push((name, key, def));
    }

    // slots and the dependency graph first: the messages about order need both
    ctx.params = defs
        .iter()
        .map(|(n, k, _)| ParamSlot {
            name: n.clone(),
            value: None,
            line: k.span.line,
        })
        .collect();
    let index_of = |name: &str, slots: &[ParamSlot]| slots.iter().position(|s| s.name == name);
    ctx.deps = defs
        .iter()
        .map(|(_, _, d)| {
            let asts: Vec<&Ast> = match d {
                Def::Scalar(_, a) | Def::Runtime(_, a, _) => a.iter().collect(),
                Def::List(items) => items.iter().filter_map(|(_, a)| a.as_ref()).collect(),
                Def::Invalid => Vec::new(),
            };
            let mut deps = Vec::new();
            for a in asts {
                for (n, _, _) in a.names() {
                    if let Some(i) = index_of(n, &ctx.params) {
                        deps.push(i);
                    }
                }
            }
            deps
        })
        .collect();

    let mut cycles: Vec<Vec<usize>> = Vec::new();
    for (k, (name, key, def)) in defs.iter().enumerate() {
        let env = Env {
            params: &ctx.params,
            visible: k,
            deps: &ctx.deps,
            var: None,
            defaults: &ctx.defaults,
        };
        let mut errors = Vec::new();
        let mut list_spans = Vec::new();
        let value = match def {
            Def::Invalid | Def::Scalar(_, None) | Def::Runtime(_, None, _) => None,
            Def::Scalar(node, Some(ast)) => match expr::resolve(ast, &env) {
                Ok(e) => Some((ParamValue::Scalar(e), false, *node)),
                Err(es) => {
                    errors.push((*node, es));
                    None
                }
            },
            Def::Runtime(node, Some(ast), runtime) => match expr::resolve(ast, &env) {
                Ok(e) => Some((ParamValue::Scalar(e), *runtime, *node)),
                Err(es) => {
                    errors.push((*node, es));
                    None
                }
            },
            Def::List(items) => {
                let mut vals = Vec::new();
                let mut ok = true;
                for (node, ast) in items {
                    let Some(ast) = ast else {
                        ok = false;
                        continue;
                    };
                    match expr::resolve(ast, &env) {
                        Ok(e) if !e.uses_runtime() => {
                            vals.push(e);
                            list_spans.push(node.span);
                        }
                        Ok(_) => {
                            ok = false;
                            errors.push((
                                *node,
                                vec![expr::ExprError::new(
                                    ast.offset,
                                    ast.len,
                                    format!("the elements of list parameter `{name}` must not depend on runtime parameters"),
                                )],
                            ));
                        }
                        Err(es) => {
                            ok = false;
                            errors.push((*node, es));
                        }
                    }
                }
                ok.then_some((ParamValue::List(vals), false, *key))
            }
        };
        for (node, mut es) in errors {
            es.retain(|e| e.cycle.is_empty() || !cycles.contains(&e.cycle));
            cycles.extend(
                es.iter()
                    .filter(|e| !e.cycle.is_empty())
                    .map(|e| e.cycle.clone()),
            );
            ctx.expr_errors(node, es);
        }
        let Some((value, runtime, _node)) = value else {
            continue;
        };
        let slot_value = match &value {
            ParamValue::Scalar(e) => {
                let v = match e.as_const() {
                    Some(v) => v,
                    None => e.eval(&ctx.defaults),
                };
                let index = model.len();
                model.push(Parameter {
                    name: name.clone(),
                    value: v,
                    runtime,
                    span: key.span,
                    definition: e.clone(),
                });
                ctx.defaults.push(v);
                if runtime {
                    ParamValue::Scalar(Expr::Param(index))
                } else if e.uses_runtime() {
                    value
                } else {
                    ParamValue::Scalar(Expr::Named(index, v))
                }
            }
            // every element is a parameter of its own, `b[1]`, `b[2]`, …
            ParamValue::List(items) => ParamValue::List(
                items
                    .iter()
                    .zip(&list_spans)
                    .enumerate()
                    .map(|(j, (e, span))| {
                        let index = model.len();
                        let v = e.eval(&ctx.defaults);
                        model.push(Parameter {
                            name: format!("{name}[{}]", j + 1),
                            value: v,
                            runtime: false,
                            span: *span,
                            definition: e.clone(),
                        });
                        ctx.defaults.push(v);
                        Expr::Named(index, v)
                    })
                    .collect(),
            ),
        };
        if let Some(slot) = ctx.params.get_mut(k) {
            slot.value = Some(slot_value);
        }
    }
    model
}
