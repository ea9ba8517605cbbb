//! The block-triangular form of J_cp from its structure (which entries are
//! identically zero): a maximum matching of rows to columns, then the
//! strongly connected components of "column j's matched row uses column k".
//! Each component is a diagonal block (a loop, or loops that must be solved
//! together); det J_cp is the product of the blocks' determinants, so the
//! runtime checks the branch sign per block (`mechgen_runtime::PassiveJoints`).

use crate::ir::Kinematics;
use std::collections::BTreeSet;

/// [`blocks`] of J_cp, the columns `passive` of the constraint Jacobian
/// (entries that fold to the constant 0 are structural zeros).
pub fn of_passive(k: &Kinematics, passive: &[usize]) -> Option<(Vec<usize>, Vec<usize>)> {
    let pattern: Vec<BTreeSet<usize>> = k
        .constraint_jacobian
        .iter()
        .map(|row| {
            passive
                .iter()
                .enumerate()
                .filter(|&(_, &c)| k.graph.value(row[c]) != Some(0.0))
                .map(|(j, _)| j)
                .collect()
        })
        .collect();
    blocks(&pattern, passive.len())
}

/// `(row_block, column_block)` for a square pattern (row i's nonzero
/// columns), blocks numbered in order of their first column; `None` when the
/// pattern is not square or structurally singular (one block is then used).
pub fn blocks(pattern: &[BTreeSet<usize>], n: usize) -> Option<(Vec<usize>, Vec<usize>)> {
    if pattern.len() != n {
        return None;
    }
    let row_of_col = matching(pattern, n)?;
    // Column j → column k when j's matched row has an entry in column k.
    let succ: Vec<Vec<usize>> = (0..n)
        .map(|j| pattern[row_of_col[j]].iter().copied().collect())
        .collect();
    let comp = components(&succ);
    // Renumber by first column.
    let mut order: Vec<usize> = Vec::new();
    for &c in &comp {
        if !order.contains(&c) {
            order.push(c);
        }
    }
    let column_block: Vec<usize> = comp
        .iter()
        .map(|c| order.iter().position(|o| o == c).unwrap_or(0))
        .collect();
    let mut row_block = vec![0; n];
    for (j, &r) in row_of_col.iter().enumerate() {
        row_block[r] = column_block[j];
    }
    Some((row_block, column_block))
}

/// The row matched to each column (augmenting paths), or `None`.
fn matching(pattern: &[BTreeSet<usize>], n: usize) -> Option<Vec<usize>> {
    let mut col_of_row: Vec<Option<usize>> = vec![None; n];
    let mut row_of_col: Vec<Option<usize>> = vec![None; n];
    fn augment(
        r: usize,
        pattern: &[BTreeSet<usize>],
        seen: &mut [bool],
        col_of_row: &mut [Option<usize>],
        row_of_col: &mut [Option<usize>],
    ) -> bool {
        for &c in &pattern[r] {
            if seen[c] {
                continue;
            }
            seen[c] = true;
            let free = match row_of_col[c] {
                None => true,
                Some(r2) => augment(r2, pattern, seen, col_of_row, row_of_col),
            };
            if free {
                row_of_col[c] = Some(r);
                col_of_row[r] = Some(c);
                return true;
            }
        }
        false
    }
    for r in 0..n {
        let mut seen = vec![false; n];
        if !augment(r, pattern, &mut seen, &mut col_of_row, &mut row_of_col) {
            return None;
        }
    }
    row_of_col.into_iter().collect()
}

/// Strongly connected components (Kosaraju): a component id per node.
fn components(succ: &[Vec<usize>]) -> Vec<usize> {
    let n = succ.len();
    let mut seen = vec![false; n];
    let mut finish = Vec::with_capacity(n);
    for s in 0..n {
        if seen[s] {
            continue;
        }
        // Iterative DFS: (node, next successor index).
        let mut stack = vec![(s, 0usize)];
        seen[s] = true;
        while let Some(&mut (v, ref mut i)) = stack.last_mut() {
            if let Some(&w) = succ[v].get(*i) {
                *i += 1;
                if !seen[w] {
                    seen[w] = true;
                    stack.push((w, 0));
                }
            } else {
                finish.push(v);
                stack.pop();
            }
        }
    }
    let mut pred = vec![Vec::new(); n];
    for (v, ws) in succ.iter().enumerate() {
        for &w in ws {
            pred[w].push(v);
        }
    }
    let mut comp = vec![usize::MAX; n];
    let mut next = 0;
    for &s in finish.iter().rev() {
        if comp[s] != usize::MAX {
            continue;
        }
        let mut stack = vec![s];
        comp[s] = next;
        while let Some(v) = stack.pop() {
            for &w in &pred[v] {
                if comp[w] == usize::MAX {
                    comp[w] = next;
                    stack.push(w);
                }
            }
        }
        next += 1;
    }
    comp
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pat(rows: &[&[usize]]) -> Vec<BTreeSet<usize>> {
        rows.iter().map(|r| r.iter().copied().collect()).collect()
    }

    #[test]
    fn two_loops_in_sequence_are_two_blocks() {
        // The Watt II: loop 1 rows use (tb, t2), loop 2 rows use (t2, te, tg).
        let p = pat(&[&[0, 1], &[0, 1], &[1, 2, 3], &[1, 2, 3]]);
        let (rows, cols) = blocks(&p, 4).unwrap();
        assert_eq!(cols, vec![0, 0, 1, 1]);
        assert_eq!(rows, vec![0, 0, 1, 1]);
    }

    #[test]
    fn coupled_and_singular_patterns() {
        let full = pat(&[&[0, 1, 2], &[0, 1, 2], &[0, 1, 2]]);
        assert_eq!(blocks(&full, 3).unwrap().1, vec![0, 0, 0]);
        // Diagonal: every column its own block.
        let diag = pat(&[&[0], &[1], &[2]]);
        assert_eq!(blocks(&diag, 3).unwrap().1, vec![0, 1, 2]);
        // Row 1 empty: structurally singular.
        assert!(blocks(&pat(&[&[0, 1], &[], &[2]]), 3).is_none());
        assert!(blocks(&pat(&[&[0]]), 2).is_none());
    }
}
