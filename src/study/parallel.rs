//! The one thread pool of the studies: sweeps and the paper's study run their points on
//! rayon, in a pool of the size the caller asks for (the command line's `--threads`, the
//! Python `sweep(threads=…)`), and faer sequential inside each point.

use crate::error::{Error, Result};

/// The most worker threads a study may ask for (the CLI's `--threads`, Python's
/// `threads`): each is an OS thread with its own stack, and far more than the cores only
/// costs (100 000 asked for used to spawn them all before the first point ran).
pub const MAX_THREADS: usize = 1024;

/// Runs `work` on `threads` workers: rayon's global pool (all cores) when `None`, else a
/// pool of its own of that many (1 to [`MAX_THREADS`], else an input error naming `key`). faer stays sequential (`Par::Seq`): the parallelism is
/// over the points. `key` names the setting in the error of a zero count (`--threads` on
/// the command line, `threads` in Python).
///
/// `work` runs on the calling thread (or the pool's); a caller that must stay responsive,
/// as Python polling for Ctrl-C, calls this on a scoped thread of its own and stops the
/// work through the study's `interrupted` callback.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    key: &str,
    work: impl FnOnce() -> Result<T> + Send,
) -> Result<T> {
    faer::set_global_parallelism(faer::Par::Seq);
    match threads {
        None => work(),
        Some(0) => Err(Error::invalid_key(key, "must be at least 1")),
        Some(n) if n > MAX_THREADS => Err(Error::invalid_key(
            key,
            format!("must be at most {MAX_THREADS} (got {n})"),
        )),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| Error::Numerical {
                stage: "thread pool",
                detail: e.to_string(),
            })?
            .install(work),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pool_of_the_size_asked_for() {
        assert_eq!(
            with_threads(Some(3), "threads", || Ok(rayon::current_num_threads())).unwrap(),
            3
        );
        let zero = with_threads(Some(0), "--threads", || Ok(())).unwrap_err();
        assert_eq!(zero.to_string(), "--threads: must be at least 1");
        let many = with_threads(Some(100_000), "--threads", || Ok(())).unwrap_err();
        assert_eq!(
            many.to_string(),
            "--threads: must be at most 1024 (got 100000)"
        );
        assert!(with_threads(Some(MAX_THREADS), "--threads", || Ok(())).is_ok());
    }
}
