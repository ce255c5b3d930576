//! Independent work items on all cores natively, in turn in wasm.

/// `f(0) … f(n−1)` in order; natively on all cores (scoped threads, each taking the next item
/// when it is free, so unequal items balance), in wasm in turn.
pub(crate) fn parallel_map<T: Send>(n: usize, f: &(dyn Fn(usize) -> T + Sync)) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get()).min(n).max(1);
        if threads > 1 {
            let next = AtomicUsize::new(0);
            let mut done: Vec<(usize, T)> = std::thread::scope(|scope| {
                let handles: Vec<_> = (0..threads)
                    .map(|_| {
                        scope.spawn(|| {
                            let mut mine = Vec::new();
                            loop {
                                let i = next.fetch_add(1, Ordering::Relaxed);
                                if i >= n {
                                    break mine;
                                }
                                mine.push((i, f(i)));
                            }
                        })
                    })
                    .collect();
                handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
            });
            done.sort_by_key(|(i, _)| *i);
            return done.into_iter().map(|(_, t)| t).collect();
        }
    }
    (0..n).map(f).collect()
}
