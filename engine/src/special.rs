//! Specialised forms of steps: the same result as the general component function in
//! [`crate::components`] for the inputs they accept, computed with less work. The machine
//! uses them when the program's plan allows ([`crate::plan`]); `tests/specialised.rs` runs
//! every shipped component both ways.

use std::cmp::Ordering;

use crate::components::cmp_real;
use crate::program::{CondorcetPolicy, DominatingPolicy, Order};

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
            let by_value = matches!(
                order,
                Order::Condorcet(CondorcetPolicy::Copeland)
                    | Order::Lexicographic
                    | Order::Dominating {
                        policy: DominatingPolicy::ParetoFronts,
                        ..
                    }
            );
            if !(order == Order::Lexicographic || (k == 1 && by_value)) {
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
