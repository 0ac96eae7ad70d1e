//! Independent work on worker threads, the answers in the input's order:
//! the searches' difference columns (`optimize/sqp.rs`) and scans
//! (`tune/mod.rs`). The answer is the same for every thread count: each
//! item is computed by the same function from the same input, and nothing
//! is combined before the whole list is back in order.

/// `f` of every item of `items`, in order, on at most `threads` threads
/// (this one among them; 1 or a single item: no thread is started). A
/// worker that could not be started leaves its items to this thread.
pub(crate) fn map<T: Sync, R: Send>(items: &[T], threads: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let n = items.len();
    let threads = threads.clamp(1, n.max(1));
    if threads == 1 {
        return items.iter().map(f).collect();
    }
    let mut out: Vec<Option<R>> = (0..n).map(|_| None).collect();
    std::thread::scope(|scope| {
        let f = &f;
        let mut handles = Vec::new();
        for w in 1..threads {
            let work = move || (w..n).step_by(threads).map(|j| (j, f(&items[j]))).collect::<Vec<_>>();
            if let Ok(h) = std::thread::Builder::new().spawn_scoped(scope, work) {
                handles.push(h);
            }
        }
        for j in (0..n).step_by(threads) {
            out[j] = Some(f(&items[j]));
        }
        for h in handles {
            if let Ok(done) = h.join() {
                for (j, r) in done {
                    out[j] = Some(r);
                }
            }
        }
    });
    out.into_iter().zip(items).map(|(r, item)| r.unwrap_or_else(|| f(item))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_answers_come_back_in_order_for_every_thread_count() {
        let items: Vec<u64> = (0..37).collect();
        let one = map(&items, 1, |x| x * x + 1);
        assert_eq!(one, items.iter().map(|x| x * x + 1).collect::<Vec<_>>());
        for threads in [2, 3, 8, 64] {
            assert_eq!(map(&items, threads, |x| x * x + 1), one, "{threads} threads");
        }
        assert!(map(&[] as &[u64], 4, |x| *x).is_empty());
        assert_eq!(map(&[5u64], 4, |x| x + 1), [6]);
        // The work is shared: more than one thread takes part.
        let ids = map(&items, 2, |_| std::thread::current().id());
        assert!(ids.iter().any(|i| *i != ids[0]), "one thread did everything");
    }
}
