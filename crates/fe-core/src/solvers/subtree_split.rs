//! Two independent halves of a factor's elimination tree, for a factorisation on two threads.
//!
//! In the supernodal elimination tree of a fill-reducing order, disjoint subtrees are
//! eliminated independently: only their common ancestors see both. Starting at the root, the
//! split walks down the chain of single-child supernodes, which becomes the separator, to
//! the first supernode with several children; their subtrees are dealt to two sides,
//! heaviest first, to the lighter side. While one subtree outweighs all the others it is
//! opened too (its root joins the separator, its children join the deal), up to
//! [`MAX_OPENINGS`] times; the deal with the least estimated time is kept. On a 2D cell
//! under AMD the root's two subtrees are the cell's halves on either side of its last
//! separator.
//!
//! The time estimate is a work measure of the factor, `Σ c_j²` over the columns (`c_j` a
//! column's entries on and below the diagonal; about twice its multiply-adds): the heavier side's subtrees, plus three
//! dense passes over the `s × s` separator (`s³/3` each: its trailing factor in each side's
//! block, the rebuild of that block, and the factor of the Schur complement,
//! [`super::two_way`]).

/// A supernode's work measure: `Σ_j c_j²` over its `size` columns, `c_j` a column's entries
/// on and below the diagonal with `below` rows under the diagonal block.
pub fn supernode_work(size: usize, below: usize) -> f64 {
    (0..size).map(|j| ((size - j + below) as f64).powi(2)).sum()
}

/// How many times a subtree that outweighs the others may be opened.
pub const MAX_OPENINGS: usize = 8;

/// The supernodal structure the split reads, in the elimination order.
pub struct Supernodes<'a> {
    /// First column of each supernode, and one past the last column at the end.
    pub begin: &'a [usize],
    /// Each supernode's row pattern below its diagonal block (ascending).
    pub patterns: &'a [&'a [usize]],
}

/// A split of the columns `0..n` of a factor (in its elimination order).
#[derive(Debug, Clone, PartialEq)]
pub struct SubtreeSplit {
    /// The two sides' columns, ascending: no column of one is an ancestor of the other's.
    pub sides: [Vec<usize>; 2],
    /// The separator's columns (the common ancestors), ascending.
    pub separator: Vec<usize>,
    /// The estimated work on the longer thread, multiply-adds.
    pub work: f64,
}

impl SubtreeSplit {
    /// The best split of `nodes`' tree, or `None` if it has no two subtrees.
    pub fn find(nodes: &Supernodes<'_>) -> Option<Self> {
        let ns = nodes.begin.len().checked_sub(1)?;
        let n = nodes.begin[ns];
        let mut of_column = vec![0; n];
        for s in 0..ns {
            of_column[nodes.begin[s]..nodes.begin[s + 1]]
                .iter_mut()
                .for_each(|x| *x = s);
        }
        let size = |s: usize| nodes.begin[s + 1] - nodes.begin[s];
        let mut parent = vec![usize::MAX; ns];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); ns];
        let mut subtree_work = vec![0.0; ns];
        for s in 0..ns {
            let below = nodes.patterns[s];
            let k = size(s);
            subtree_work[s] += supernode_work(k, below.len());
            if let Some(&first) = below.first() {
                let p = of_column[first];
                parent[s] = p;
                children[p].push(s);
                let w = subtree_work[s];
                subtree_work[p] += w;
            }
        }
        let mut frontier: Vec<usize> = (0..ns).filter(|&s| parent[s] == usize::MAX).collect();
        let mut chain: Vec<usize> = Vec::new();
        // (work, side 0's subtree roots, side 1's, the separator's supernodes)
        let mut best: Option<(f64, [Vec<usize>; 2], Vec<usize>)> = None;
        for _ in 0..=MAX_OPENINGS {
            // Single children: the chain grows until the tree branches.
            while frontier.len() == 1 {
                let s = frontier[0];
                chain.push(s);
                frontier = children[s].clone();
            }
            if frontier.is_empty() {
                break;
            }
            frontier.sort_by(|&a, &b| subtree_work[b].total_cmp(&subtree_work[a]).then(a.cmp(&b)));
            let (mut groups, mut loads) = ([Vec::new(), Vec::new()], [0.0, 0.0]);
            for &s in &frontier {
                let g = usize::from(loads[1] < loads[0]);
                groups[g].push(s);
                loads[g] += subtree_work[s];
            }
            let s_cols: usize = chain.iter().map(|&s| size(s)).sum();
            let work = loads[0].max(loads[1]) + (s_cols as f64).powi(3);
            if best.as_ref().is_none_or(|b| work < b.0) {
                best = Some((work, groups.clone(), chain.clone()));
            }
            // Open the heaviest subtree when it outweighs all the others together.
            let heaviest = frontier[0];
            if subtree_work[heaviest] <= frontier[1..].iter().map(|&s| subtree_work[s]).sum::<f64>() {
                break;
            }
            chain.push(heaviest);
            frontier.remove(0);
            frontier.extend_from_slice(&children[heaviest]);
        }
        let (work, [g0, g1], chain) = best?;
        let columns = |roots: &[usize]| {
            let mut cols = Vec::new();
            let mut stack = roots.to_vec();
            while let Some(s) = stack.pop() {
                cols.extend(nodes.begin[s]..nodes.begin[s + 1]);
                stack.extend_from_slice(&children[s]);
            }
            cols.sort_unstable();
            cols
        };
        let split = Self {
            sides: [columns(&g0), columns(&g1)],
            separator: {
                let mut cols: Vec<usize> = chain.iter().flat_map(|&s| nodes.begin[s]..nodes.begin[s + 1]).collect();
                cols.sort_unstable();
                cols
            },
            work,
        };
        (!split.sides[0].is_empty() && !split.sides[1].is_empty()).then_some(split)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tree of supernodes given by their sizes and patterns.
    fn split(begin: &[usize], patterns: &[Vec<usize>]) -> Option<SubtreeSplit> {
        let patterns: Vec<&[usize]> = patterns.iter().map(Vec::as_slice).collect();
        SubtreeSplit::find(&Supernodes {
            begin,
            patterns: &patterns,
        })
    }

    #[test]
    fn the_root_chain_separates_two_subtrees() {
        // Supernodes: 0 {0,1} and 1 {2,3} under 2 {4}; 3 {5} under 4 {6}; 2 and 4 under the
        // chain 5 {7} -> 6 {8, 9}.
        let begin = [0, 2, 4, 5, 6, 7, 8, 10];
        let patterns = vec![
            vec![4, 7],
            vec![4, 8],
            vec![7, 8],
            vec![6],
            vec![7, 9],
            vec![8, 9],
            vec![],
        ];
        let s = split(&begin, &patterns).unwrap();
        assert_eq!(s.separator, vec![7, 8, 9]);
        assert_eq!(s.sides, [vec![0, 1, 2, 3, 4], vec![5, 6]]);
        // The heavier side's work (supernodes 0, 1 and 2: 25 + 25 + 9) and the separator's
        // three dense passes (3³); opening subtree 2 as well would cost 38 + 4³.
        assert_eq!(s.work, 59.0 + 27.0);
    }

    #[test]
    fn a_chain_has_no_split() {
        let begin = [0, 1, 2, 3];
        let patterns = vec![vec![1], vec![2], vec![]];
        assert!(split(&begin, &patterns).is_none());
        assert!(split(&[0], &[]).is_none());
    }
}
