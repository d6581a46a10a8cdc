//! A two-thread team for the kernels of mid-size matrices (512 to 16 383 rows).
//!
//! rayon hands work to a sleeping worker through the operating system (a futex wake-up,
//! 5-50 µs on this project's machines), longer than a Gauss-Seidel sweep of a 5 120-cell
//! matrix (~15 µs), so below [`crate::linear::par::PAR_MIN`] rows the kernels ran on one
//! thread. The team is one helper thread that spins on a job counter between jobs: the
//! caller posts a job (one atomic store), runs part 0 while the helper runs part 1, and waits
//! for the helper's done counter, ~0.1-0.2 µs of hand-over in all. When the helper has not
//! claimed part 1 by the time part 0 is done (parked, or descheduled on a busy machine), the
//! caller runs part 1 itself, so a job never waits for a helper that is not running. Both
//! spinning threads yield their core every 64 polls (a thread of another run waiting for the
//! core gets it), and when the helper keeps missing jobs while awake the next
//! [`BACKOFF_JOBS`] jobs run on the caller alone: two 2-thread V1 runs at once on 2 cores
//! took 1.7x the time of the same runs without the team before these three measures, about
//! the same time after them (README, session 27). After [`SPIN_TIME`] without a job the
//! helper parks (and the next job unparks it), so a long serial stretch or a rayon section
//! does not keep a core busy.
//!
//! The team is only a way of running two parts at once: which entries make up part 0 and
//! part 1 is fixed by the callers from the length alone ([`crate::linear::par`]), so results
//! are the same with the team, without it (one thread) and for any thread count.
//!
//! It is used when the calling rayon pool has at least two threads, nobody else holds it
//! (a second caller runs both parts itself), and no [`reserve`]d or [`join`]ed section is
//! running (sections that keep both cores busy by themselves hold it for their duration).
//! `GRANFOAM_TEAM=0` switches it off.

use std::cell::UnsafeCell;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::OnceLock;
use std::thread::{self, Thread};

/// Jobs run on the caller alone once the helper keeps missing jobs while awake (its core
/// taken: another process wants the cores, so the team's spinning only slows both down).
const BACKOFF_JOBS: u32 = 2000;

/// A miss while awake adds [`MISS_STRIKES`] strikes, a job the helper took removes one;
/// [`STRIKES_OUT`] strikes start a back-off (a miss now and then, a preemption by the
/// system, does not; misses in a tenth of the jobs or more do).
const MISS_STRIKES: u32 = 8;
const STRIKES_OUT: u32 = 64;

/// How long the helper polls the job counter before it parks.
const SPIN_TIME: std::time::Duration = std::time::Duration::from_micros(200);

/// A job: part index → work; borrowed from the caller's stack for the job's duration.
type Job = *const (dyn Fn(usize) + Sync);

struct Team {
    /// Held by a caller of [`run2`] for its job, or by a [`reserve`]d section.
    busy: AtomicBool,
    /// Set while a reserved section runs: the helper parks at once.
    hold: AtomicBool,
    /// Number of the last job posted.
    posted: AtomicU64,
    /// Number of the last job whose part 1 was claimed (by the helper, or by the caller when
    /// the helper had not started it by the time part 0 was done).
    claimed: AtomicU64,
    /// Number of the last job the helper finished.
    done: AtomicU64,
    /// The helper is parked (or about to park).
    sleeping: AtomicBool,
    /// Part 1 panicked on the helper.
    panicked: AtomicBool,
    /// Jobs still to run without the team (see [`BACKOFF_JOBS`]).
    backoff: std::sync::atomic::AtomicU32,
    /// Misses while awake, weighted (see [`MISS_STRIKES`]); touched by the busy holder only.
    strikes: std::sync::atomic::AtomicU32,
    /// The job of `posted` (written by the holder of `busy` before it posts).
    job: UnsafeCell<Option<Job>>,
    helper: OnceLock<Thread>,
}

// SAFETY: `job` is written only by the holder of `busy` before the Release store of
// `posted` and read by the helper only after it has claimed the job (`claimed` e - 1 -> e,
// after its Acquire load of `posted`); a holder whose job the helper claimed waits for
// `done` (Acquire) before it releases `busy` or returns, so the job outlives its use, and a
// holder that claimed part 1 itself leaves the helper nothing to read.
unsafe impl Sync for Team {}
unsafe impl Send for Team {}

static TEAM: OnceLock<Option<&'static Team>> = OnceLock::new();

fn team() -> Option<&'static Team> {
    *TEAM.get_or_init(|| {
        if std::env::var("GRANFOAM_TEAM").is_ok_and(|v| v == "0") {
            return None;
        }
        let t: &'static Team = Box::leak(Box::new(Team {
            busy: AtomicBool::new(false),
            hold: AtomicBool::new(false),
            posted: AtomicU64::new(0),
            claimed: AtomicU64::new(0),
            done: AtomicU64::new(0),
            sleeping: AtomicBool::new(false),
            panicked: AtomicBool::new(false),
            backoff: std::sync::atomic::AtomicU32::new(0),
            strikes: std::sync::atomic::AtomicU32::new(0),
            job: UnsafeCell::new(None),
            helper: OnceLock::new(),
        }));
        let h = thread::Builder::new()
            .name("granfoam-team".into())
            .spawn(move || helper_loop(t))
            .ok()?;
        let _ = t.helper.set(h.thread().clone());
        Some(t)
    })
}

fn helper_loop(t: &'static Team) {
    let mut seen = 0u64;
    loop {
        let mut spins = 0u32;
        let mut since = std::time::Instant::now();
        let e = loop {
            let e = t.posted.load(Ordering::Acquire);
            if e != seen {
                break e;
            }
            spins = spins.wrapping_add(1);
            if !t.hold.load(Ordering::Relaxed) {
                if !spins.is_multiple_of(64) {
                    std::hint::spin_loop();
                    continue;
                }
                if since.elapsed() < SPIN_TIME {
                    // a thread waiting for this core (another process's) gets it
                    thread::yield_now();
                    continue;
                }
            }
            t.sleeping.store(true, Ordering::SeqCst);
            if t.posted.load(Ordering::SeqCst) == seen {
                thread::park();
            }
            t.sleeping.store(false, Ordering::SeqCst);
            since = std::time::Instant::now();
        };
        seen = e;
        #[cfg(test)]
        if tests::HELPER_DECLINES.load(Ordering::Relaxed) {
            continue;
        }
        if t.claimed
            .compare_exchange(e - 1, e, Ordering::AcqRel, Ordering::Relaxed)
            .is_err()
        {
            // the caller ran part 1 itself (this thread came too late); the job may be gone
            continue;
        }
        // SAFETY: see `unsafe impl Sync for Team`; claimed, so the caller waits for `done`
        let job = unsafe { (*t.job.get()).expect("a posted job") };
        if catch_unwind(AssertUnwindSafe(|| unsafe { (*job)(1) })).is_err() {
            t.panicked.store(true, Ordering::Relaxed);
        }
        t.done.store(e, Ordering::Release);
    }
}

/// The team, when this call may use it: two or more threads in the calling pool, the team
/// free (taken: `busy` set; the caller must release it).
fn acquire() -> Option<&'static Team> {
    if rayon::current_num_threads() < 2 {
        return None;
    }
    let t = team()?;
    if t.backoff.load(Ordering::Relaxed) > 0 {
        let _ = t
            .backoff
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |b| b.checked_sub(1));
        return None;
    }
    t.busy
        .compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed)
        .ok()
        .map(|_| t)
}

/// `f(0)` and `f(1)`, on two threads when the team is free (`f(0)` on the caller's).
pub(crate) fn run2<F: Fn(usize) + Sync>(f: F) {
    let Some(t) = acquire() else {
        f(0);
        f(1);
        return;
    };
    let job: &(dyn Fn(usize) + Sync) = &f;
    // SAFETY: the lifetime is erased for the helper; this function does not return (or
    // unwind) before the helper has finished with it (the wait below)
    let job: Job = unsafe { std::mem::transmute::<&(dyn Fn(usize) + Sync), Job>(job) };
    unsafe { *t.job.get() = Some(job) };
    let e = t.posted.load(Ordering::Relaxed) + 1;
    t.posted.store(e, Ordering::SeqCst);
    let asleep = t.sleeping.load(Ordering::SeqCst);
    if asleep {
        if let Some(h) = t.helper.get() {
            h.unpark();
        }
    }
    let mine = catch_unwind(AssertUnwindSafe(|| f(0)));
    // a helper that has not started part 1 yet (parked, or its core taken by another
    // process) is not waited for: the caller runs part 1 itself
    let stolen = t
        .claimed
        .compare_exchange(e - 1, e, Ordering::AcqRel, Ordering::Relaxed)
        .is_ok();
    let mut theirs = false;
    let mut second = Ok(());
    if stolen {
        // a parked helper is late by its wake-up; one that was awake lost its core
        if !asleep {
            let s = t.strikes.load(Ordering::Relaxed) + MISS_STRIKES;
            if s >= STRIKES_OUT {
                t.strikes.store(0, Ordering::Relaxed);
                t.backoff.store(BACKOFF_JOBS, Ordering::Relaxed);
            } else {
                t.strikes.store(s, Ordering::Relaxed);
            }
        }
        second = catch_unwind(AssertUnwindSafe(|| f(1)));
    } else {
        let s = t.strikes.load(Ordering::Relaxed);
        if s > 0 {
            t.strikes.store(s - 1, Ordering::Relaxed);
        }
        let mut polls = 0u32;
        while t.done.load(Ordering::Acquire) != e {
            polls += 1;
            if !polls.is_multiple_of(64) {
                std::hint::spin_loop();
            } else {
                thread::yield_now();
            }
        }
        theirs = t.panicked.swap(false, Ordering::Relaxed);
    }
    t.busy.store(false, Ordering::Release);
    if let Err(p) = mine.and(second) {
        resume_unwind(p);
    }
    assert!(!theirs, "a kernel panicked on the team's helper thread");
}

/// `[f(0), f(1)]`, on two threads when the team is free.
pub(crate) fn map2<P: Send + Default, F: Fn(usize) -> P + Sync>(f: F) -> [P; 2] {
    let out = Slots([UnsafeCell::new(P::default()), UnsafeCell::new(P::default())]);
    let slots = &out;
    run2(|i| {
        let v = f(i);
        // SAFETY: run2 calls each index once; slot i is written only by that call
        unsafe { slots.set(i, v) };
    });
    let [a, b] = out.0;
    [a.into_inner(), b.into_inner()]
}

struct Slots<P>([UnsafeCell<P>; 2]);
// SAFETY: each slot is written by one call of `run2`'s job and read after run2 returns
unsafe impl<P: Send> Sync for Slots<P> {}

impl<P> Slots<P> {
    /// # Safety
    /// One writer per slot, no reader until the job is over.
    unsafe fn set(&self, i: usize, v: P) {
        *self.0[i].get() = v;
    }
}

/// A slice split at `h` whose two parts the two calls of a [`run2`] job take, one each.
pub(crate) struct Halves {
    ptr: *mut f64,
    len: usize,
    h: usize,
}

// SAFETY: the parts are disjoint and each is handed out once (see `part`)
unsafe impl Sync for Halves {}

impl Halves {
    /// `a` split at `h` (clamped to its length).
    pub fn new(a: &mut [f64], h: usize) -> Self {
        Halves {
            ptr: a.as_mut_ptr(),
            len: a.len(),
            h: h.min(a.len()),
        }
    }

    /// Part `i` (0: `..h`, 1: `h..`) and its start.
    ///
    /// # Safety
    /// Each part is taken at most once while the split slice is borrowed (one call of a
    /// [`run2`] job per index).
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn part(&self, i: usize) -> (usize, &mut [f64]) {
        let (s, e) = if i == 0 {
            (0, self.h)
        } else {
            (self.h, self.len)
        };
        (s, std::slice::from_raw_parts_mut(self.ptr.add(s), e - s))
    }
}

/// `(a(), b())`, on two threads when the team is free (`a` on the caller's thread); the team
/// is held meanwhile, so kernels inside run on their own thread.
pub(crate) fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    use std::sync::Mutex;
    let (fa, fb) = (Mutex::new(Some(a)), Mutex::new(Some(b)));
    let (ra, rb) = (Mutex::new(None), Mutex::new(None));
    run2(|i| {
        if i == 0 {
            if let Some(f) = take(&fa) {
                *ra.lock().unwrap_or_else(|e| e.into_inner()) = Some(f());
            }
        } else if let Some(f) = take(&fb) {
            *rb.lock().unwrap_or_else(|e| e.into_inner()) = Some(f());
        }
    });
    (
        ra.into_inner()
            .ok()
            .flatten()
            .expect("join: first part ran"),
        rb.into_inner()
            .ok()
            .flatten()
            .expect("join: second part ran"),
    )
}

/// The value out of a mutex-held option (a poisoned lock still gives it).
fn take<T>(m: &std::sync::Mutex<Option<T>>) -> Option<T> {
    m.lock().unwrap_or_else(|e| e.into_inner()).take()
}

/// `f()` with the team held: kernels called inside (on any thread) run on one thread. For
/// sections that keep both cores busy by themselves (`rayon::join` of the two phases).
pub(crate) fn reserve<R>(f: impl FnOnce() -> R) -> R {
    let t = acquire();
    if let Some(t) = t {
        t.hold.store(true, Ordering::Relaxed);
    }
    let r = catch_unwind(AssertUnwindSafe(f));
    if let Some(t) = t {
        t.hold.store(false, Ordering::Relaxed);
        t.busy.store(false, Ordering::Release);
    }
    r.unwrap_or_else(|p| resume_unwind(p))
}

/// The team held until the guard is dropped, on whichever thread: kernels called meanwhile
/// run on their caller's thread alone and the helper parks. For work on another thread
/// beside the caller's (the two keep two cores busy by themselves).
pub(crate) struct Hold(Option<&'static Team>);

impl Drop for Hold {
    fn drop(&mut self) {
        if let Some(t) = self.0 {
            t.hold.store(false, Ordering::Relaxed);
            t.busy.store(false, Ordering::Release);
        }
    }
}

/// Hold the team (see [`Hold`]); a team someone else holds is left alone.
pub(crate) fn hold() -> Hold {
    let t = acquire();
    if let Some(t) = t {
        t.hold.store(true, Ordering::Relaxed);
    }
    Hold(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    /// Test hook: the helper leaves every job to its caller (a helper that never runs).
    pub(super) static HELPER_DECLINES: AtomicBool = AtomicBool::new(false);

    #[test]
    fn the_caller_runs_part_1_when_the_helper_does_not_come() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        HELPER_DECLINES.store(true, Ordering::Relaxed);
        let on_caller = pool.install(|| {
            let caller = thread::current().id();
            (0..200)
                .map(|_| {
                    let ids = std::sync::Mutex::new(Vec::new());
                    run2(|_| ids.lock().unwrap().push(thread::current().id()));
                    let ids = ids.into_inner().unwrap();
                    assert_eq!(ids.len(), 2);
                    ids.iter().all(|&i| i == caller)
                })
                .filter(|&b| b)
                .count()
        });
        HELPER_DECLINES.store(false, Ordering::Relaxed);
        // every job ran both parts on the caller, without waiting for the helper (before
        // the caller could take part 1 itself, this test hung)
        assert_eq!(on_caller, 200);
    }

    #[test]
    fn a_held_team_leaves_kernels_to_their_caller_until_released_on_another_thread() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        pool.install(|| {
            for _ in 0..50 {
                let h = hold();
                let caller = thread::current().id();
                for _ in 0..20 {
                    let ids = std::sync::Mutex::new(Vec::new());
                    run2(|_| ids.lock().unwrap().push(thread::current().id()));
                    assert_eq!(*ids.lock().unwrap(), vec![caller, caller]);
                }
                // released by the thread that ran the work beside (a job of the pool)
                rayon::in_place_scope(|s| s.spawn(move |_| drop(h)));
                // the team is free again: a new hold takes it (other tests of this binary
                // may hold it a moment: retried)
                if team().is_some() {
                    let start = std::time::Instant::now();
                    loop {
                        let again = hold();
                        if again.0.is_some() {
                            break;
                        }
                        assert!(start.elapsed().as_secs() < 10, "the team stayed held");
                        thread::yield_now();
                    }
                }
                let hits = [AtomicUsize::new(0), AtomicUsize::new(0)];
                run2(|i| {
                    hits[i].fetch_add(1, Ordering::Relaxed);
                });
                assert_eq!(hits.map(|h| h.load(Ordering::Relaxed)), [1, 1]);
            }
        });
    }

    #[test]
    fn both_parts_run_once_on_any_pool() {
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                for _ in 0..1000 {
                    let hits = [AtomicUsize::new(0), AtomicUsize::new(0)];
                    run2(|i| {
                        hits[i].fetch_add(1, Ordering::Relaxed);
                    });
                    assert_eq!(hits[0].load(Ordering::Relaxed), 1);
                    assert_eq!(hits[1].load(Ordering::Relaxed), 1);
                    let [a, b] = map2(|i| 10 * i + 1);
                    assert_eq!((a, b), (1, 11));
                    // join: each closure once, a kernel inside runs both of its parts
                    let (x, y) = join(
                        || 7,
                        || {
                            let [p, q] = map2(|i| i + 1);
                            format!("{p}{q}")
                        },
                    );
                    assert_eq!((x, y.as_str()), (7, "12"));
                }
            });
        }
    }

    #[test]
    fn halves_cover_the_slice() {
        let mut a = vec![0.0; 11];
        let hv = Halves::new(&mut a, 8);
        run2(|i| {
            // SAFETY: one call per index
            let (s, p) = unsafe { hv.part(i) };
            for (k, v) in p.iter_mut().enumerate() {
                *v = (s + k) as f64;
            }
        });
        assert!(a.iter().enumerate().all(|(k, &v)| v == k as f64));
    }

    #[test]
    fn a_panic_in_either_part_reaches_the_caller_and_frees_the_team() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        pool.install(|| {
            for bad in [0, 1] {
                let r = catch_unwind(|| run2(|i| assert_ne!(i, bad, "part {bad}")));
                assert!(r.is_err());
            }
            let hits = AtomicUsize::new(0);
            run2(|_| {
                hits.fetch_add(1, Ordering::Relaxed);
            });
            assert_eq!(hits.load(Ordering::Relaxed), 2);
            let inside = reserve(|| {
                let n = AtomicUsize::new(0);
                run2(|_| {
                    n.fetch_add(1, Ordering::Relaxed);
                });
                n.load(Ordering::Relaxed)
            });
            assert_eq!(inside, 2);
        });
    }
}
