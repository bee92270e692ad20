//! The draw's parallel loops (vertices, setup chunks, window positions, tiles) through one
//! non-generic driver, so that rayon's plumbing is compiled once rather than once per program:
//! a parallel iterator over a program's own types instantiates rayon's splitting, job and
//! join code for each of them, and that was 28 % of the LLVM IR of a crate drawing a dozen
//! programs. The closures run on the current pool ([`crate::Pipeline`] installs its own).

use std::sync::Mutex;

use rayon::prelude::*;

/// Calls `job(i)` for every `i` in `0..n`, in parallel, in tasks of at least `min_len` indices.
/// The only rayon loop of the draw: its one instantiation serves every program.
pub(crate) fn for_each_index(n: usize, min_len: usize, job: &(dyn Fn(usize) + Sync)) {
    (0..n).into_par_iter().with_min_len(min_len.max(1)).for_each(job);
}

/// `job(item)` for every item, in parallel, each item moved into its call; the results in item
/// order. Each item and result waits in its own slot (a lock taken once, never contended).
pub(crate) fn map_items<T: Send, R: Send>(items: Vec<T>, job: impl Fn(T) -> R + Sync) -> Vec<R> {
    let slots: Vec<Mutex<Option<T>>> = items.into_iter().map(|t| Mutex::new(Some(t))).collect();
    let results: Vec<Mutex<Option<R>>> = slots.iter().map(|_| Mutex::new(None)).collect();
    for_each_index(slots.len(), 1, &|i| {
        let item = take(&slots[i]).expect("each item is taken once");
        let r = job(item);
        *results[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
    });
    results
        .into_iter()
        .map(|r| {
            r.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .expect("every job ran")
        })
        .collect()
}

/// The slot's value, taken out.
fn take<T>(slot: &Mutex<Option<T>>) -> Option<T> {
    slot.lock().unwrap_or_else(|e| e.into_inner()).take()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_once_in_order() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
        let out = pool.install(|| map_items((0..1000u32).collect(), |i| i * 2));
        assert_eq!(out, (0..1000).map(|i| i * 2).collect::<Vec<_>>());
        assert!(map_items(Vec::<u8>::new(), |i| i).is_empty());
    }

    #[test]
    fn mutable_borrows_move_into_their_jobs() {
        let mut data = vec![0u32; 100];
        let chunks: Vec<&mut [u32]> = data.chunks_mut(7).collect();
        map_items(chunks, |c| c.iter_mut().for_each(|v| *v += 1));
        assert!(data.iter().all(|&v| v == 1));
    }
}
