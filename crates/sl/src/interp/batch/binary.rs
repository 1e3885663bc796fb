//! Lane-wise binary operators on registers: arithmetic in place on a temporary operand,
//! comparisons and logic.

use super::*;

/// Lane-wise binary operation on registers (types verified); arithmetic writes into a
/// temporary operand's lanes in place ([`zip_in_place`]).
pub(crate) fn binary(op: BinaryOp, a: Reg, b: Reg, n: usize) -> Reg {
    use BinaryOp as O;
    match (a, b) {
        (Reg::F(x), Reg::F(y)) if op.is_arithmetic() => Reg::F(match op {
            O::Add => zip_in_place(x, y, n, |a, b| a + b),
            O::Sub => zip_in_place(x, y, n, |a, b| a - b),
            O::Mul => zip_in_place(x, y, n, |a, b| a * b),
            _ => zip_in_place(x, y, n, |a, b| a / b),
        }),
        (Reg::V(x), Reg::V(y)) if op.is_arithmetic() => Reg::V(match op {
            O::Add => zip_in_place(x, y, n, |a, b| a + b),
            O::Sub => zip_in_place(x, y, n, |a, b| a - b),
            O::Mul => zip_in_place(x, y, n, |a, b| a * b),
            _ => zip_in_place(x, y, n, |a, b| a / b),
        }),
        (a, b) => compare_or_combine(op, &a, &b, n),
    }
}

/// The binary operations that do not produce their operands' type in place: comparisons, dot
/// and cross products, matrix and logic operations.
pub(super) fn compare_or_combine(op: BinaryOp, a: &Reg, b: &Reg, n: usize) -> Reg {
    use BinaryOp as O;
    match (a, b) {
        (Reg::F(x), Reg::F(y)) => match op {
            O::Lt => Reg::B(zip(x, y, n, |a, b| a < b)),
            O::Le => Reg::B(zip(x, y, n, |a, b| a <= b)),
            O::Gt => Reg::B(zip(x, y, n, |a, b| a > b)),
            O::Ge => Reg::B(zip(x, y, n, |a, b| a >= b)),
            O::Eq => Reg::B(zip(x, y, n, |a, b| a == b)),
            O::Ne => Reg::B(zip(x, y, n, |a, b| a != b)),
            _ => Reg::F(x.clone()),
        },
        (Reg::V(x), Reg::V(y)) => match op {
            O::Dot => Reg::F(zip(x, y, n, |a, b| a.dot(b))),
            O::Cross => Reg::V(zip(x, y, n, |a, b| a.cross(b))),
            O::Eq => Reg::B(zip(x, y, n, |a, b| a == b)),
            O::Ne => Reg::B(zip(x, y, n, |a, b| a != b)),
            _ => Reg::V(x.clone()),
        },
        (Reg::M(x), Reg::M(y)) => match op {
            O::Add => Reg::M(zip(x, y, n, |a, b| a + b)),
            O::Sub => Reg::M(zip(x, y, n, |a, b| a - b)),
            O::Mul => Reg::M(zip(x, y, n, |a, b| a * b)),
            O::Div => Reg::M(zip(x, y, n, |a, b| a * b.inverse())),
            O::Eq => Reg::B(zip(x, y, n, |a, b| a == b)),
            O::Ne => Reg::B(zip(x, y, n, |a, b| a != b)),
            _ => Reg::M(x.clone()),
        },
        (Reg::B(x), Reg::B(y)) => match op {
            O::And => Reg::B(zip(x, y, n, |a, b| a && b)),
            O::Or => Reg::B(zip(x, y, n, |a, b| a || b)),
            _ => Reg::B(x.clone()),
        },
        (Reg::S(x), Reg::S(y)) => match op {
            O::Eq => Reg::B(Lanes::U(x == y)),
            O::Ne => Reg::B(Lanes::U(x != y)),
            _ => Reg::S(x.clone()),
        },
        (a, _) => a.clone(),
    }
}
