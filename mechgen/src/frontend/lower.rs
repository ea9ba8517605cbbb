//! The top level of a mechanism file: required fields, then parameters, joints,
//! chains (with `repeat` copies), closures, the end-effector and the task.

use crate::model::{Closure, Constrain, Mechanism, Space};

use super::chains::{read_chains, ChainDecl, ChainTable};
use super::diagnostic::{Diagnostic, Span};
use super::fields::{substitute, Copy, Ctx};
use super::joints::{read_joints, Decl};
use super::params::read_parameters;
use super::repeat::read_repeat;
use super::suggest;
use super::yaml::Node;

pub const TOP_FIELDS: &[&str] = &[
    "format",
    "name",
    "description",
    "space",
    "parameters",
    "joints",
    "chains",
    "closures",
    "end_effector",
    "task",
    "repeat",
];

const REQUIRED: &[&str] = &["format", "name", "space", "joints", "chains"];

/// Checks a parsed file and builds the model; every problem found is returned.
pub fn lower(file: &str, root: &Node) -> Result<Mechanism, Vec<Diagnostic>> {
    let mut ctx = Ctx::new(file);
    let m = lower_in(&mut ctx, root);
    match m {
        Some(m) if !ctx.has_errors() => Ok(m),
        _ => {
            if ctx.diags.is_empty() {
                ctx.err(Span::start(), "the mechanism could not be read", None);
            }
            Err(ctx.diags)
        }
    }
}

fn lower_in(ctx: &mut Ctx, root: &Node) -> Option<Mechanism> {
    if root.as_map().is_none() {
        ctx.err(
            root.span,
            format!(
                "a mechanism file is a mapping of fields (`format: 1`, `name: ...`, ...), got {}",
                root.describe()
            ),
            Some("see docs/format.md or `mechgen help format` for the fields".to_string()),
        );
        return None;
    }
    let f = ctx.fields(root, TOP_FIELDS, "the mechanism")?;
    // `joints` and `chains` may come from `repeat` blocks alone
    let repeats = f.has("repeat");
    let missing: Vec<&str> = REQUIRED
        .iter()
        .copied()
        .filter(|r| !f.has(r) && !(repeats && (*r == "joints" || *r == "chains")))
        .filter(|r| !f.suggested.iter().any(|s| s == r))
        .collect();
    if !missing.is_empty() {
        let list = suggest::one_of(&missing).replace(" or ", " and ");
        let noun = if missing.len() == 1 {
            "field"
        } else {
            "fields"
        };
        ctx.err(
            Span::new(root.span.line, root.span.col, 1),
            format!("missing required {noun} {list}"),
            Some(
                "every mechanism file has `format`, `name`, `space`, `joints` and `chains`"
                    .to_string(),
            ),
        );
    }

    if let Some(n) = f.get("format") {
        read_format(ctx, n);
    }
    let name = f.get("name").map(|n| read_name(ctx, n)).unwrap_or_default();

    let description = f
        .get("description")
        .and_then(|n| ctx.scalar_text(n, "`description`", "a text"));

    // space
    let space = f
        .get("space")
        .and_then(|n| ctx.keyword(n, "space", &["planar", "spatial"]))
        .map(|s| {
            if s == "planar" {
                Space::Planar
            } else {
                Space::Spatial
            }
        });
    ctx.space = space;

    let parameters = read_parameters(ctx, f.get("parameters"));
    let blocks = read_repeat(ctx, f.get("repeat"));

    // joints: top level, then the repeat copies in order
    let mut jdecls = Vec::new();
    if let Some(j) = f.get("joints") {
        if j.as_map().is_some_and(<[(Node, Node)]>::is_empty) || j.is_empty_value() {
            ctx.err(
                j.span,
                "`joints` is empty",
                Some(
                    "declare the joints: `theta1: { type: revolute, actuated: true }`".to_string(),
                ),
            );
        } else {
            for (n, k, v) in ctx.named_entries(j, "`joints`") {
                jdecls.push(Decl {
                    name: n,
                    key: k,
                    value: v,
                    copy: None,
                });
            }
        }
    }
    let mut cdecls = Vec::new();
    if let Some(c) = f.get("chains") {
        if c.as_map().is_some_and(<[(Node, Node)]>::is_empty) || c.is_empty_value() {
            ctx.err(
                c.span,
                "`chains` is empty",
                Some("a mechanism has at least one chain from the base frame".to_string()),
            );
        } else {
            for (n, k, v) in ctx.named_entries(c, "`chains`") {
                cdecls.push(ChainDecl {
                    name: n,
                    key: k,
                    value: v,
                    copy: None,
                });
            }
        }
    }
    for b in &blocks {
        let jentries = b
            .joints
            .map(|j| ctx.named_entries(j, "`joints` of the repeat block"))
            .unwrap_or_default();
        let centries = b
            .chains
            .map(|c| ctx.named_entries(c, "`chains` of the repeat block"))
            .unwrap_or_default();
        for &v in &b.values {
            let copy = Copy {
                var: b.var.clone(),
                value: v,
            };
            for (n, k, val) in &jentries {
                jdecls.push(Decl {
                    name: substitute(n, Some(&copy)),
                    key: k,
                    value: val,
                    copy: Some(copy.clone()),
                });
            }
            for (n, k, val) in &centries {
                cdecls.push(ChainDecl {
                    name: substitute(n, Some(&copy)),
                    key: k,
                    value: val,
                    copy: Some(copy.clone()),
                });
            }
        }
    }
    if repeats && !ctx.has_errors() {
        for (what, empty) in [("joints", jdecls.is_empty()), ("chains", cdecls.is_empty())] {
            if empty {
                ctx.err(
                    Span::new(root.span.line, root.span.col, 1),
                    format!("the mechanism has no {what}"),
                    Some(format!(
                        "declare `{what}` at the top level or in a `repeat` block"
                    )),
                );
            }
        }
    }
    let joints = read_joints(ctx, jdecls);
    let chains = read_chains(ctx, cdecls, &joints);

    let used = super::mimic::with_masters(&joints, &chains.used);
    for (i, e) in joints.entries.iter().enumerate() {
        if !used.contains(&i) {
            ctx.err(
                e.span,
                format!("joint `{}` is declared but not used in any chain", e.name),
                Some(format!(
                    "add `- joint: {}` to a chain, or remove the joint",
                    e.name
                )),
            );
        }
    }

    let before = ctx.diags.len();
    let closures = read_closures(ctx, f.get("closures"), &chains);
    let closure_errors = ctx.diags.len() > before;
    let end_effector = read_end_effector(
        ctx,
        f.get("end_effector"),
        &closures,
        closure_errors,
        &chains,
        root.span,
    );
    let task = read_task(ctx, f.get("task"), space);

    Some(Mechanism {
        name,
        description,
        source: ctx.file.to_string(),
        space: space?,
        parameters,
        joints: joints.joints,
        coupled: joints.coupled,
        chains: chains.chains,
        closures,
        end_effector: end_effector?,
        task: task?,
        locked: Vec::new(),
    })
}

/// `format: 1`.
pub fn read_format(ctx: &mut Ctx, n: &Node) {
    match n.text() {
        Some("1") => {}
        Some(t) if !t.is_empty() => {
            let v = ctx.number(n, "`format`", false);
            if v != Some(1.0) && v.is_some() {
                ctx.err(
                    n.span,
                    format!("unsupported format `{t}`"),
                    Some("this mechgen reads format 1: write `format: 1`".to_string()),
                );
            }
        }
        _ => {
            ctx.err(
                n.span,
                format!("expected `1` for `format`, got {}", n.describe()),
                Some("write `format: 1`".to_string()),
            );
        }
    }
}

/// `name:`, a snake_case name that is not a Rust keyword (empty when in error).
pub fn read_name(ctx: &mut Ctx, n: &Node) -> String {
    if let Some(t) = ctx.scalar_text(n, "`name`", "a snake_case name") {
        if !suggest::is_snake_case(&t) {
            let hint = match suggest::to_snake_case(&t) {
                Some(s) => format!("the name becomes a Rust module: try `{s}`"),
                None => "the name becomes a Rust module: lowercase letters, digits and `_`, starting with a letter".to_string(),
            };
            ctx.err(
                n.span,
                format!("the name `{t}` is not snake_case"),
                Some(hint),
            );
        } else if suggest::is_rust_keyword(&t) {
            ctx.err(
                n.span,
                format!("the name `{t}` is a Rust keyword"),
                Some(format!(
                    "the name becomes a Rust module: try `{t}_mechanism`"
                )),
            );
        } else {
            return t;
        }
    }
    String::new()
}

fn chain_ref(ctx: &mut Ctx, n: &Node, chains: &ChainTable, what: &str) -> Option<usize> {
    let t = ctx.scalar_text(n, what, "a chain name")?;
    match chains.by_name.get(&t) {
        Some(&i) => Some(i),
        None => {
            let hint = suggest::did_you_mean(&t, chains.names()).unwrap_or_else(|| {
                let names: Vec<&str> = chains.names().collect();
                if names.is_empty() {
                    "no chain is defined".to_string()
                } else {
                    format!("the chains are {}", suggest::one_of(&names))
                }
            });
            let msg = if what == "end_effector" {
                format!("end_effector `{t}` is not a chain")
            } else {
                format!("undefined chain `{t}` in {what}")
            };
            ctx.err(n.span, msg, Some(hint));
            None
        }
    }
}

fn read_closures(ctx: &mut Ctx, node: Option<&Node>, chains: &ChainTable) -> Vec<Closure> {
    let mut out = Vec::new();
    let Some(node) = node else { return out };
    if node.is_empty_value() {
        return out;
    }
    let Some(items) = node.as_seq() else {
        ctx.err(
            node.span,
            format!(
                "expected a list of closures for `closures`, got {}",
                node.describe()
            ),
            Some("write `closures:` then `- chains: [chain1, chain2]`".to_string()),
        );
        return out;
    };
    for item in items {
        let Some(f) = ctx.fields(item, &["chains", "constrain"], "a closure") else {
            continue;
        };
        let constrain = match f.get("constrain") {
            None => Some(Constrain::Pose),
            Some(n) => ctx
                .keyword(n, "`constrain`", &["pose", "position"])
                .map(|k| {
                    if k == "pose" {
                        Constrain::Pose
                    } else {
                        Constrain::Position
                    }
                }),
        };
        let Some(cn) = f.get("chains") else {
            if f.suggested.iter().any(|s| s == "chains") {
                continue;
            }
            ctx.err(
                item.span,
                "closure without `chains`",
                Some(
                    "name the chains whose end frames coincide: `chains: [chain1, chain2]`"
                        .to_string(),
                ),
            );
            continue;
        };
        let Some(names) = cn.as_seq() else {
            ctx.err(
                cn.span,
                format!(
                    "expected a list of chain names for `chains` of a closure, got {}",
                    cn.describe()
                ),
                Some("write `chains: [chain1, chain2]`".to_string()),
            );
            continue;
        };
        let mut ids: Vec<usize> = Vec::new();
        let mut ok = true;
        for n in names {
            match chain_ref(ctx, n, chains, "a closure") {
                Some(i) => {
                    if ids.contains(&i) {
                        ctx.err(
                            n.span,
                            format!(
                                "chain `{}` is named twice in this closure",
                                n.text().unwrap_or("")
                            ),
                            Some("a closure names each chain once".to_string()),
                        );
                        ok = false;
                    } else {
                        ids.push(i);
                    }
                }
                None => ok = false,
            }
        }
        if names.len() < 2 {
            ctx.err(
                cn.span,
                format!("a closure joins two or more chains; this one names {}", names.len()),
                Some("list every chain whose end frame meets the others': `chains: [chain1, chain2]`".to_string()),
            );
            ok = false;
        }
        if let (true, Some(constrain)) = (ok, constrain) {
            out.push(Closure {
                chains: ids,
                constrain,
                span: item.span,
                selection: None,
            });
        }
    }
    out
}

fn read_end_effector(
    ctx: &mut Ctx,
    node: Option<&Node>,
    closures: &[Closure],
    closure_errors: bool,
    chains: &ChainTable,
    root: Span,
) -> Option<usize> {
    if let Some(n) = node {
        return chain_ref(ctx, n, chains, "end_effector");
    }
    if let Some(c) = closures.first() {
        return c.chains.first().copied();
    }
    match chains.chains.len() {
        0 => None,
        1 => Some(0),
        k => {
            // with erroneous closures the default is unknown; they are reported already
            if !closure_errors {
                ctx.err(
                    Span::new(root.line, root.col, 1),
                    format!("missing `end_effector`: there are {k} chains and no closure"),
                    Some(format!(
                        "name the chain whose end frame is the task frame: `end_effector: {}`",
                        chains.chains.first().map_or("chain1", |c| c.name.as_str())
                    )),
                );
            }
            None
        }
    }
}

fn read_task(ctx: &mut Ctx, node: Option<&Node>, space: Option<Space>) -> Option<Vec<usize>> {
    let all = |s: Space| (0..s.twist_dim()).collect::<Vec<_>>();
    let Some(node) = node else {
        return space.map(all);
    };
    let Some(items) = node.as_seq() else {
        let hint = match node.text() {
            Some(t) if !t.is_empty() => format!("write a list: `task: [{t}]`"),
            _ => "write a list such as `task: [x, y, phi]`".to_string(),
        };
        ctx.err(
            node.span,
            format!(
                "expected a list of posture components for `task`, got {}",
                node.describe()
            ),
            Some(hint),
        );
        return None;
    };
    if items.is_empty() {
        ctx.err(
            node.span,
            "`task` is empty",
            Some(
                "list the controlled components, or omit `task` to control all of them".to_string(),
            ),
        );
        return None;
    }
    let mut rows = Vec::new();
    let mut ok = true;
    for it in items {
        let Some(t) = ctx.scalar_text(it, "a task component", "a posture component name") else {
            ok = false;
            continue;
        };
        let Some(space) = space else { continue };
        let names = space.task_names();
        match names.iter().position(|n| *n == t) {
            Some(r) => {
                if rows.contains(&r) {
                    ctx.err(
                        it.span,
                        format!("task component `{t}` is listed twice"),
                        None,
                    );
                    ok = false;
                } else {
                    rows.push(r);
                }
            }
            None => {
                let other = match space {
                    Space::Planar => Space::Spatial,
                    Space::Spatial => Space::Planar,
                };
                let hint = if other.task_names().contains(&t.as_str()) {
                    format!(
                        "`{t}` is a component of {} space; {} space has {}",
                        other.as_str(),
                        space.as_str(),
                        suggest::one_of(names).replace(" or ", " and ")
                    )
                } else {
                    suggest::did_you_mean(&t, names.iter().copied()).unwrap_or_else(|| {
                        format!(
                            "the components of {} space are {}",
                            space.as_str(),
                            suggest::one_of(names).replace(" or ", " and ")
                        )
                    })
                };
                ctx.err(
                    it.span,
                    format!("`{t}` is not a task component of {} space", space.as_str()),
                    Some(hint),
                );
                ok = false;
            }
        }
    }
    rows.sort_unstable();
    (ok && space.is_some()).then_some(rows)
}
