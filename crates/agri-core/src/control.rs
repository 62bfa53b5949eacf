//! Stopping a plan early: a time budget ([`PlanConfig::time_budget_s`](crate::PlanConfig)), a
//! [`Cancel`] flag another thread sets, and a progress callback that is told the stage and how far
//! it is. [`plan_with()`](crate::plan_with) runs a plan under a [`Control`]; the stages call
//! [`checkpoint`] in their long loops (the direction search, rows, routing, transits, the fleet and
//! sortie cuts, the checker), which returns [`AgriError::Stopped`] once the flag is set or the
//! budget spent, so a stop takes effect within milliseconds and the error unwinds as any other.
//!
//! One step has no checkpoint inside: the checker's polygon overlay of every spray strip, tens of
//! milliseconds on the largest fields. In a controlled plan it runs on a helper thread while the
//! planning thread keeps watching the flag ([`interruptible`]); a stop returns at once and the
//! helper finishes on its own, its result dropped.
//!
//! The control of the plan being made lives in a thread-local for the duration of the call (set
//! and cleared by a guard, also on a panic): the core plans on the calling thread (the helper
//! above plans nothing and sees no control), so each thread sees its own plan's control and
//! several plans may run at once on several threads. A checkpoint outside a controlled plan costs one thread-local read and changes nothing, so plans
//! without a budget, a flag or a callback are those of [`plan()`](crate::plan) byte for byte.

use crate::error::{AgriError, Result};
use std::cell::RefCell;
use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// A cancel flag: clone it, hand one clone to [`Control::with_cancel`], and call
/// [`Cancel::cancel`] on another from any thread; the plan stops at its next checkpoint with
/// [`Stop::Cancelled`].
///
/// ```
/// let c = agri_core::control::Cancel::new();
/// let other = c.clone();
/// assert!(!c.is_cancelled());
/// other.cancel();
/// assert!(c.is_cancelled());
/// ```
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A flag not set.
    pub fn new() -> Self {
        Cancel::default()
    }

    /// Sets the flag: every plan holding a clone stops at its next checkpoint.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether the flag is set.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// A cancel test: given the stage's name, whether to stop.
pub type CancelIfFn = dyn Fn(&str) -> bool + Send + Sync;

/// A progress callback: the stage's name and the fraction of that stage done, 0 to 1.
pub type ProgressFn = dyn Fn(&str, f64) + Send + Sync;

/// A caller's hold on a plan: a cancel flag, another cancel test (for a flag the caller keeps
/// elsewhere, such as the C API's `const volatile int *`), and a progress callback. Each is
/// optional; [`Control::default`] has none and plans exactly as [`plan()`](crate::plan).
#[derive(Clone, Default)]
pub struct Control {
    cancel: Option<Cancel>,
    cancel_if: Option<Arc<CancelIfFn>>,
    progress: Option<Arc<ProgressFn>>,
}

impl fmt::Debug for Control {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Control")
            .field("cancel", &self.cancel)
            .field("cancel_if", &self.cancel_if.is_some())
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

impl Control {
    /// No flag, no callback.
    pub fn new() -> Self {
        Control::default()
    }

    /// With the cancel flag `c`.
    pub fn with_cancel(mut self, c: Cancel) -> Self {
        self.cancel = Some(c);
        self
    }

    /// With a test called at every checkpoint with the stage's name: the plan stops when it
    /// returns true. It must be cheap (a load of a flag); it also serves to measure how far
    /// apart the checkpoints are (tests/cancel.rs).
    pub fn with_cancel_if(mut self, f: impl Fn(&str) -> bool + Send + Sync + 'static) -> Self {
        self.cancel_if = Some(Arc::new(f));
        self
    }

    /// With a progress callback, called at the start and end of each stage and as it goes on
    /// (at most every [`PROGRESS_EVERY_S`] within a stage): the stage's name and the fraction of
    /// it done. It runs on the planning thread, between two steps of the plan.
    pub fn with_progress(mut self, f: impl Fn(&str, f64) + Send + Sync + 'static) -> Self {
        self.progress = Some(Arc::new(f));
        self
    }

    fn cancelled(&self, stage: &str) -> bool {
        self.cancel.as_ref().is_some_and(Cancel::is_cancelled) || self.cancel_if.as_ref().is_some_and(|f| f(stage))
    }
}

/// Why a plan stopped early: the error [`AgriError::Stopped`] holds (exit code 3).
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// The caller's flag was set.
    Cancelled {
        /// The stage running then.
        stage: &'static str,
    },
    /// The time budget was spent.
    TimeBudget {
        /// The budget, s.
        budget_s: f64,
        /// The stage running then.
        stage: &'static str,
    },
}

impl Stop {
    /// The stage that was running when the plan stopped.
    pub fn stage(&self) -> &'static str {
        match self {
            Stop::Cancelled { stage } | Stop::TimeBudget { stage, .. } => stage,
        }
    }
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Cancelled { stage } => write!(f, "cancelled at stage {stage}"),
            Stop::TimeBudget { budget_s, stage } => {
                write!(f, "time budget of {budget_s} s exceeded at stage {stage}")
            }
        }
    }
}

/// Least time between two progress calls within a stage, s: often enough for a progress bar,
/// rarely enough that a slow callback does not slow the plan.
pub const PROGRESS_EVERY_S: f64 = 0.05;

/// The plan being made on this thread.
struct Active {
    control: Control,
    started: Instant,
    budget_s: Option<f64>,
    last_progress: Option<Instant>,
}

thread_local! {
    static ACTIVE: RefCell<Option<Active>> = const { RefCell::new(None) };
}

/// Clears this thread's control when the controlled call returns or unwinds.
struct Reset;

impl Drop for Reset {
    fn drop(&mut self) {
        ACTIVE.with(|a| {
            if let Ok(mut a) = a.try_borrow_mut() {
                *a = None;
            }
        });
    }
}

/// Runs `f` under `control` with the time budget `budget_s` counted from now. Inside a controlled
/// call already (a stage that plans again, as the mission item budget does) it just runs `f`,
/// under the outer control and budget.
pub(crate) fn run<T>(control: &Control, budget_s: Option<f64>, f: impl FnOnce() -> Result<T>) -> Result<T> {
    let nested = ACTIVE.with(|a| a.try_borrow().map_or(true, |a| a.is_some()));
    if nested
        || (control.cancel.is_none() && control.cancel_if.is_none() && control.progress.is_none() && budget_s.is_none())
    {
        return f();
    }
    ACTIVE.with(|a| {
        *a.borrow_mut() =
            Some(Active { control: control.clone(), started: Instant::now(), budget_s, last_progress: None });
    });
    let _reset = Reset;
    f()
}

/// Whether the plan on this thread must stop, and why: `Ok` outside a controlled plan.
fn stop_now(stage: &'static str) -> Result<()> {
    ACTIVE.with(|a| {
        let Ok(a) = a.try_borrow() else { return Ok(()) };
        let Some(s) = a.as_ref() else { return Ok(()) };
        if s.control.cancelled(stage) {
            return Err(AgriError::Stopped(Stop::Cancelled { stage }));
        }
        if let Some(budget_s) = s.budget_s {
            if s.started.elapsed().as_secs_f64() > budget_s {
                return Err(AgriError::Stopped(Stop::TimeBudget { budget_s, stage }));
            }
        }
        Ok(())
    })
}

/// A point in a long loop of `stage` where the plan may stop: [`AgriError::Stopped`] when the
/// caller's flag is set or the time budget is spent, else `Ok`.
pub(crate) fn checkpoint(stage: &'static str) -> Result<()> {
    stop_now(stage)
}

/// [`checkpoint`], and a progress report of `fraction` (0 to 1) of `stage` done. The reports
/// within a stage are sent at most every [`PROGRESS_EVERY_S`]; 0 and 1 always are.
pub(crate) fn progress(stage: &'static str, fraction: f64) -> Result<()> {
    stop_now(stage)?;
    let edge = fraction <= 0.0 || fraction >= 1.0;
    let callback = ACTIVE.with(|a| {
        let Ok(mut a) = a.try_borrow_mut() else { return None };
        let s = a.as_mut()?;
        let cb = s.control.progress.clone()?;
        let now = Instant::now();
        let due = s.last_progress.is_none_or(|t| now.duration_since(t).as_secs_f64() >= PROGRESS_EVERY_S);
        if !(edge || due) {
            return None;
        }
        s.last_progress = Some(now);
        Some(cb)
    });
    // Called with the thread-local let go, so that the callback may plan on this thread too.
    if let Some(cb) = callback {
        cb(stage, fraction.clamp(0.0, 1.0));
    }
    Ok(())
}

/// How often a thread waiting in [`interruptible`] looks at the flag and the budget, s.
const POLL_S: f64 = 0.001;

/// Whether this thread is making a controlled plan.
fn active() -> bool {
    ACTIVE.with(|a| a.try_borrow().is_ok_and(|a| a.is_some()))
}

/// Runs `f`, one step that has no checkpoint inside (a polygon overlay of the whole plan, which
/// takes tens of milliseconds on a large field), so that a stop still takes effect at once: in a
/// controlled plan `f` runs on a helper thread while this one looks at the flag and the budget
/// every [`POLL_S`]; on a stop this thread returns [`AgriError::Stopped`] and the helper finishes
/// `f` on its own and drops what it made. Outside a controlled plan (or when no thread can be
/// started) `f` runs here. Either way `f` computes the same result.
pub(crate) fn interruptible<T: Send + 'static>(
    stage: &'static str,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T> {
    if !active() {
        return Ok(f());
    }
    let job = Arc::new(std::sync::Mutex::new(Some(f)));
    let (tx, rx) = std::sync::mpsc::channel();
    let theirs = job.clone();
    let spawned = std::thread::Builder::new().name(format!("agri {stage}")).spawn(move || {
        let f = theirs.lock().ok().and_then(|mut g| g.take());
        if let Some(f) = f {
            let _ = tx.send(f());
        }
    });
    if spawned.is_err() {
        let f = job.lock().ok().and_then(|mut g| g.take());
        return f.map(|f| f()).ok_or_else(|| AgriError::Internal(format!("stage {stage}: no thread and no job")));
    }
    loop {
        match rx.recv_timeout(std::time::Duration::from_secs_f64(POLL_S)) {
            Ok(v) => return Ok(v),
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => checkpoint(stage)?,
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                return Err(AgriError::Internal(format!("stage {stage}: its thread panicked")))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn outside_a_controlled_call_nothing_stops() {
        assert!(checkpoint("x").is_ok());
        assert!(progress("x", 0.5).is_ok());
    }

    #[test]
    fn a_set_flag_stops_at_the_next_checkpoint_and_the_control_is_cleared_after() {
        let c = Cancel::new();
        let ctl = Control::new().with_cancel(c.clone());
        let r = run(&ctl, None, || {
            checkpoint("one")?;
            c.cancel();
            checkpoint("two")?;
            Ok(())
        });
        let e = r.unwrap_err();
        assert_eq!(e, AgriError::Stopped(Stop::Cancelled { stage: "two" }));
        assert_eq!(e.to_string(), "cancelled at stage two");
        assert_eq!(e.kind().exit_code(), 3);
        // The flag stays set, but this thread is no longer under that control.
        assert!(checkpoint("after").is_ok());
    }

    #[test]
    fn a_spent_budget_names_itself_and_the_stage() {
        let e = run(&Control::new(), Some(0.001), || -> Result<()> {
            loop {
                checkpoint("direction")?;
            }
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "time budget of 0.001 s exceeded at stage direction");
    }

    #[test]
    fn progress_reaches_the_callback_and_a_nested_run_keeps_the_outer_control() {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let s2 = seen.clone();
        let ctl = Control::new().with_progress(move |stage, f| s2.lock().unwrap().push((stage.to_string(), f)));
        run(&ctl, None, || {
            progress("a", 0.0)?;
            // Within PROGRESS_EVERY_S of the last: not sent; the end of a stage always is.
            progress("a", 0.5)?;
            run(&Control::new(), None, || progress("a", 1.0))
        })
        .unwrap();
        assert_eq!(*seen.lock().unwrap(), vec![("a".to_string(), 0.0), ("a".to_string(), 1.0)]);
    }

    #[test]
    fn an_interruptible_step_gives_its_result_or_stops_at_once() {
        // Outside a controlled plan: run here.
        assert_eq!(interruptible("s", || 7).unwrap(), 7);
        let c = Cancel::new();
        let ctl = Control::new().with_cancel(c.clone());
        assert_eq!(run(&ctl, None, || interruptible("s", || 8)).unwrap(), 8);
        let slow = || {
            std::thread::sleep(std::time::Duration::from_millis(300));
            9
        };
        c.cancel();
        let t = Instant::now();
        let e = run(&ctl, None, || interruptible("overlay", slow)).unwrap_err();
        assert_eq!(e.to_string(), "cancelled at stage overlay");
        assert!(t.elapsed().as_millis() < 200, "{:?}", t.elapsed());
    }

    #[test]
    fn cancel_if_is_asked_at_each_checkpoint() {
        let ctl = Control::new().with_cancel_if(|_| true);
        assert_eq!(run(&ctl, None, || checkpoint("s")).unwrap_err().to_string(), "cancelled at stage s");
    }
}
