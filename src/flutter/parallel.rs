//! Independent work items on all cores natively, in turn in wasm.

/// `f(0) … f(n−1)` in order; natively on all cores (scoped threads over contiguous chunks), in
/// wasm in turn.
pub(crate) fn parallel_map<T: Send>(n: usize, f: &(dyn Fn(usize) -> T + Sync)) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let threads = std::thread::available_parallelism().map_or(1, |t| t.get()).min(n).max(1);
        if threads > 1 {
            let chunk = n.div_ceil(threads);
            return std::thread::scope(|scope| {
                let handles: Vec<_> = (0..n).step_by(chunk).map(|lo| scope.spawn(move || (lo..(lo + chunk).min(n)).map(f).collect::<Vec<T>>())).collect();
                handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
            });
        }
    }
    (0..n).map(f).collect()
}
