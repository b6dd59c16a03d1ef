//! Specialised forms of steps: the same result as the general component function in
//! [`crate::components`] for the inputs they accept, computed with less work. The machine
//! uses them when the program's plan allows ([`crate::plan`]); `tests/specialised.rs` runs
//! every shipped component both ways.

use std::cmp::Ordering;

use crate::components::{cmp_real, ranks_by_value};
use crate::program::{DominatingPolicy, EliminateCount, Order, Take, TakeCount};
use crate::rng::Rng;

/// Whether TAKE `take` after ORDER `order` can be computed from a one-column evaluation's
/// values alone: the order ranks by value or is majority rule (rank 0 for the maximum, 1 for
/// the rest), and TAKE needs only which alternatives have rank 0 or the worst rank.
pub(crate) fn fusable(order: Order, take: Take) -> bool {
    let majority = matches!(
        order,
        Order::Dominating {
            policy: DominatingPolicy::MajorityRule,
            ..
        }
    );
    (ranks_by_value(order) || majority)
        && matches!(
            take,
            Take::TakeBest { .. }
                | Take::EliminateWorst {
                    n: EliminateCount::AllTied,
                    ..
                }
        )
}

/// The positions of the values that satisfy `keep`, in order.
fn positions(column: &[f64], keep: impl Fn(f64) -> bool) -> impl Iterator<Item = u32> {
    column
        .iter()
        .enumerate()
        .filter(move |(_, v)| keep(**v))
        .map(|(p, _)| p as u32)
}

/// Appends the positions of the values that satisfy `keep` to `out`, in order.
fn push_positions(column: &[f64], keep: impl Fn(f64) -> bool, out: &mut Vec<u32>) {
    out.reserve(column.len());
    for (p, &v) in column.iter().enumerate() {
        if keep(v) {
            out.push(p as u32);
        }
    }
}

/// ORDER then TAKE on a one-column evaluation `column` (all finite), for a [`fusable`] pair:
/// writes the positions TAKE would take from ORDER's dense ranks into `out`, drawing from
/// `rng` exactly as TAKE does.
///
/// By value, rank 0 is the maximum and the worst rank the minimum. Under majority rule rank
/// 0 is the maximum and every other value has rank 1; strict majority rule gives everyone
/// rank 0 when the maximum is shared. Either way all ranks are 0 when every value is equal.
#[inline]
pub(crate) fn take_by_value(
    order: Order,
    take: Take,
    column: &[f64],
    rng: &mut Rng,
    out: &mut Vec<u32>,
) {
    out.clear();
    // Two alternatives (a paired comparison): every fusable order ranks the larger first and
    // ties both at rank 0, so each TAKE is a comparison.
    if let [a, b] = *column {
        let larger = u32::from(b > a);
        match take {
            Take::TakeBest {
                n: TakeCount::AllTied,
                ..
            } if a == b => out.extend_from_slice(&[0, 1]),
            Take::TakeBest {
                n: TakeCount::One,
                random_ties,
            } if a == b => out.push(if random_ties { rng.below(2) as u32 } else { 0 }),
            Take::TakeBest {
                n: TakeCount::One,
                random_ties: true,
            } => {
                // One tied for best: the draw TAKE makes among one.
                rng.below(1);
                out.push(larger);
            }
            Take::EliminateWorst { force_take, .. } if a == b => {
                if force_take {
                    out.extend_from_slice(&[0, 1]);
                }
            }
            _ => out.push(larger),
        }
        return;
    }
    let Some((&first, rest)) = column.split_first() else {
        return;
    };
    // The values are finite, so the float comparisons agree with `cmp_real` (both zeros
    // compare equal either way).
    let (mut max, mut min) = (first, first);
    for &v in rest {
        max = if v > max { v } else { max };
        min = if v < min { v } else { min };
    }
    let is = |v: f64, m: f64| v == m;
    let (majority, strict) = match order {
        Order::Dominating {
            policy: DominatingPolicy::MajorityRule,
            strict,
        } => (true, strict),
        _ => (false, false),
    };
    let shared = || column.iter().filter(|v| is(**v, max)).count() > 1;
    let all_best = is(min, max) || (strict && shared());
    let best = |v: f64| all_best || is(v, max);
    match take {
        Take::TakeBest {
            n: TakeCount::AllTied,
            ..
        } => push_positions(column, best, out),
        Take::TakeBest {
            n: TakeCount::One,
            random_ties,
        } => {
            let tied = column.iter().filter(|v| best(**v)).count();
            let pick = if random_ties {
                rng.below(tied as u64) as usize
            } else {
                0
            };
            if let Some(p) = positions(column, best).nth(pick) {
                out.push(p);
            }
        }
        Take::EliminateWorst { force_take, .. } => {
            if all_best {
                if force_take {
                    out.extend(0..column.len() as u32);
                }
                return;
            }
            // Majority rule's worst rank is everything below the maximum.
            if majority {
                push_positions(column, |v| is(v, max), out);
            } else {
                push_positions(column, |v| !is(v, min), out);
            }
        }
        // Not fusable: `fusable` said so.
        _ => {}
    }
}

/// ORDER for one or two rows, by comparison instead of a sort: writes the dense ranks into
/// `out` and returns true, or returns false (leaving `out` alone) when it does not apply.
/// It applies to one row under every order, and to two rows under the orders that rank by
/// value when there is one measure (Copeland, lexicographic, Pareto fronts) and under
/// lexicographic order with any number of measures. `e` is the `n x k` column-major
/// evaluation, all finite.
#[inline]
pub(crate) fn order_pair(order: Order, e: &[f64], n: usize, k: usize, out: &mut Vec<u32>) -> bool {
    match n {
        1 => {
            out.clear();
            out.push(0);
            true
        }
        2 => {
            if !(order == Order::Lexicographic || (k == 1 && ranks_by_value(order))) {
                return false;
            }
            // Row 0 against row 1, column by column; later columns break ties.
            let mut first = Ordering::Equal;
            for column in e.chunks_exact(2).take(k) {
                if let [a, b] = column {
                    first = cmp_real(*a, *b);
                    if first != Ordering::Equal {
                        break;
                    }
                }
            }
            out.clear();
            match first {
                Ordering::Equal => out.extend_from_slice(&[0, 0]),
                Ordering::Greater => out.extend_from_slice(&[0, 1]),
                Ordering::Less => out.extend_from_slice(&[1, 0]),
            }
            true
        }
        _ => false,
    }
}
