//! `repeat:` blocks: `{ for: { i: 1..6 }, joints: {...}, chains: {...} }`, copied
//! once per value with `{i}` replaced in names and `i` defined in expressions.

use super::expr;
use super::fields::{check_name, expr_span, format_number, Ctx};
use super::yaml::Node;

/// Most copies one block may make.
pub const MAX_COPIES: usize = 1000;

pub struct Block<'n> {
    pub var: String,
    pub values: Vec<f64>,
    pub joints: Option<&'n Node>,
    pub chains: Option<&'n Node>,
}

const BLOCK_FIELDS: &[&str] = &["for", "joints", "chains"];

pub fn read_repeat<'n>(ctx: &mut Ctx, node: Option<&'n Node>) -> Vec<Block<'n>> {
    let mut out = Vec::new();
    let Some(node) = node else { return out };
    if node.is_empty_value() {
        return out;
    }
    let Some(items) = node.as_seq() else {
        ctx.err(
            node.span,
            format!(
                "expected a list of repeat blocks for `repeat`, got {}",
                node.describe()
            ),
            Some(
                "write `repeat:` then `- for: { i: 1..6 }` with `joints:` and `chains:` under it"
                    .to_string(),
            ),
        );
        return out;
    };
    for item in items {
        let Some(f) = ctx.fields(item, BLOCK_FIELDS, "a repeat block") else {
            continue;
        };
        let Some(for_node) = f.get("for") else {
            ctx.err(
                item.span,
                "repeat block without `for`",
                Some("add `for: { i: 1..6 }` (or `for: { i: [1, 2, 4] }`)".to_string()),
            );
            continue;
        };
        if !f.has("joints") && !f.has("chains") {
            ctx.err(
                item.span,
                "repeat block with nothing to repeat",
                Some("add `joints:` or `chains:` to the block".to_string()),
            );
        }
        let Some(fmap) = for_node.as_map() else {
            ctx.err(
                for_node.span,
                format!(
                    "expected a mapping like `{{ i: 1..6 }}` for `for`, got {}",
                    for_node.describe()
                ),
                None,
            );
            continue;
        };
        if fmap.len() != 1 {
            ctx.err(
                for_node.span,
                format!("`for` takes one variable, got {}", fmap.len()),
                Some(
                    "write `for: { i: 1..6 }`; nest a second block for a second index".to_string(),
                ),
            );
            continue;
        }
        let (vk, vv) = &fmap[0];
        let Some(var) = ctx.key_text(vk, "`for`") else {
            continue;
        };
        if !check_name(ctx, &var, vk.span, "loop variable") {
            continue;
        }
        if expr::is_reserved(&var) || ctx.params.iter().any(|p| p.name == var) {
            ctx.err(
                vk.span,
                format!("loop variable `{var}` has the name of a parameter or function"),
                Some("pick another name, such as `i`".to_string()),
            );
            continue;
        }
        let Some(values) = read_values(ctx, vv, &var) else {
            continue;
        };
        out.push(Block {
            var,
            values,
            joints: f.get("joints"),
            chains: f.get("chains"),
        });
    }
    out
}

fn read_values(ctx: &mut Ctx, node: &Node, var: &str) -> Option<Vec<f64>> {
    let mut values = Vec::new();
    if let Some(items) = node.as_seq() {
        if items.is_empty() {
            ctx.err(
                node.span,
                format!("`{var}` takes no values"),
                Some("list the values, as in `[1, 2, 4]`".to_string()),
            );
            return None;
        }
        if items.len() > MAX_COPIES {
            ctx.err(node.span, format!("more than {MAX_COPIES} copies"), None);
            return None;
        }
        let mut ok = true;
        for it in items {
            match ctx.number(it, &format!("a value of `{var}`"), false) {
                Some(v) if v.fract() == 0.0 => {
                    if values.contains(&v) {
                        ctx.err(
                            it.span,
                            format!("value {} of `{var}` is listed twice", format_number(v)),
                            None,
                        );
                        ok = false;
                    }
                    values.push(v);
                }
                Some(v) => {
                    ctx.err(
                        it.span,
                        format!("the values of `{var}` are whole numbers, got {v}"),
                        None,
                    );
                    ok = false;
                }
                None => ok = false,
            }
        }
        return ok.then_some(values);
    }
    let text = ctx.scalar_text(
        node,
        &format!("`{var}`"),
        "a range like `1..6` or a list like `[1, 2, 4]`",
    )?;
    let Some(dots) = text.find("..") else {
        ctx.err(
            node.span,
            format!(
                "expected a range like `1..6` or a list like `[1, 2, 4]` for `{var}`, got `{text}`"
            ),
            None,
        );
        return None;
    };
    let lo_text = &text[..dots];
    let hi_text = &text[dots + 2..];
    let hi_offset = text[..dots + 2].chars().count();
    let lo = bound(ctx, node, lo_text, 0)?;
    let hi = bound(ctx, node, hi_text, hi_offset)?;
    if lo > hi {
        ctx.err(
            node.span,
            format!("the range `{text}` is empty"),
            Some("ranges count up and include both ends: `1..6` is 1, 2, 3, 4, 5, 6".to_string()),
        );
        return None;
    }
    if hi - lo >= MAX_COPIES as i64 {
        ctx.err(
            node.span,
            format!("the range `{text}` makes more than {MAX_COPIES} copies"),
            None,
        );
        return None;
    }
    values.extend((lo..=hi).map(|v| v as f64));
    Some(values)
}

/// One end of a range: a whole number (an expression of parameters is allowed).
fn bound(ctx: &mut Ctx, node: &Node, text: &str, offset: usize) -> Option<i64> {
    let shift = |mut es: Vec<expr::ExprError>| {
        for e in &mut es {
            e.offset += offset;
        }
        es
    };
    let env = ctx.env();
    let r = expr::read(text, &env);
    match r {
        Ok(e)
            if e.as_const()
                .is_some_and(|v| v.fract() == 0.0 && v.abs() < 1e9) =>
        {
            e.as_const().map(|v| v as i64)
        }
        Ok(_) => {
            let len = text.chars().count();
            let span = expr_span(node, offset, len);
            ctx.err(
                span,
                "the ends of a range are whole numbers known when generating code",
                None,
            );
            None
        }
        Err(es) => {
            ctx.expr_errors(node, shift(es));
            None
        }
    }
}
