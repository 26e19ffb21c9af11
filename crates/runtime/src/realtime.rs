//! Real-time setup of the loop's thread, each step optional and reported: `mlockall` (no
//! page faults in the loop), CPU pinning, SCHED_FIFO. None is needed to run; each needs
//! privileges (root or `CAP_SYS_NICE`/`CAP_IPC_LOCK`), and a refusal is reported, not fatal.

/// What the set-up achieved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RealtimeReport {
    /// Memory locked.
    pub locked: Result<(), String>,
    /// Pinned to this CPU.
    pub pinned: Option<Result<usize, String>>,
    /// SCHED_FIFO at the maximum priority.
    pub fifo: Result<(), String>,
}

impl RealtimeReport {
    /// One line.
    pub fn text(&self) -> String {
        let r = |x: &Result<(), String>| match x {
            Ok(()) => "yes".to_string(),
            Err(e) => format!("no ({e})"),
        };
        let pin = match &self.pinned {
            None => "not asked".to_string(),
            Some(Ok(c)) => format!("CPU {c}"),
            Some(Err(e)) => format!("no ({e})"),
        };
        format!(
            "real-time: mlockall {}, pinned {pin}, SCHED_FIFO {}",
            r(&self.locked),
            r(&self.fifo)
        )
    }
}

/// Lock the process's memory, now and from now on (no page faults in the loop: a code
/// path run for the first time otherwise faults its pages in, for milliseconds).
pub fn lock_memory() -> Result<(), String> {
    use nix::sys::mman::{MlockAllFlags, mlockall};
    mlockall(MlockAllFlags::MCL_CURRENT | MlockAllFlags::MCL_FUTURE).map_err(|e| e.to_string())
}

/// Lock memory, pin the calling thread to `cpu` (if given) and make it SCHED_FIFO.
pub fn setup(cpu: Option<usize>) -> RealtimeReport {
    let locked = lock_memory();
    let pinned = cpu.map(|c| {
        let mut set = nix::sched::CpuSet::new();
        set.set(c)
            .and_then(|()| nix::sched::sched_setaffinity(nix::unistd::Pid::from_raw(0), &set))
            .map(|()| c)
            .map_err(|e| e.to_string())
    });
    use thread_priority::{
        RealtimeThreadSchedulePolicy, ThreadPriority, ThreadSchedulePolicy,
        set_thread_priority_and_policy, thread_native_id,
    };
    let fifo = set_thread_priority_and_policy(
        thread_native_id(),
        ThreadPriority::Max,
        ThreadSchedulePolicy::Realtime(RealtimeThreadSchedulePolicy::Fifo),
    )
    .map_err(|e| format!("{e:?}"));
    RealtimeReport {
        locked,
        pinned,
        fifo,
    }
}
