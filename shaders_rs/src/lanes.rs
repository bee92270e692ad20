//! Four fragments in lanes: a `[T; 4]` built or mapped lane by lane, lane 0 first, as
//! `std::array::from_fn` and `<[T; 4]>::map` do. Written out, so that each use compiles to four
//! calls of its closure: the standard library's forms instantiate a chain of generic helpers for
//! every closure (about ten times the code before inlining), and the lane-wide stages use them
//! once per program the pipeline compiles.

/// `[f(0), f(1), f(2), f(3)]`, in that order.
#[inline(always)]
pub fn from_fn4<U>(mut f: impl FnMut(usize) -> U) -> [U; 4] {
    [f(0), f(1), f(2), f(3)]
}

/// `[f(a), f(b), f(c), f(d)]` for `lanes = [a, b, c, d]`, in that order.
#[inline(always)]
pub fn map4<T, U>(lanes: [T; 4], mut f: impl FnMut(T) -> U) -> [U; 4] {
    let [a, b, c, d] = lanes;
    [f(a), f(b), f(c), f(d)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_in_order_as_the_standard_forms() {
        let mut calls = Vec::new();
        let built = from_fn4(|l| {
            calls.push(l);
            l * 10
        });
        assert_eq!(built, std::array::from_fn::<usize, 4, _>(|l| l * 10));
        let mapped = map4(built, |v| {
            calls.push(v);
            v + 1
        });
        assert_eq!(mapped, built.map(|v| v + 1));
        assert_eq!(calls, [0, 1, 2, 3, 0, 10, 20, 30]);
    }
}
