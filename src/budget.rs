//! Bounded memory and time for every statement.
//!
//! Two limits, besides the deterministic work limit of the exact engine, keep a runaway
//! computation (a student's typo such as a product of forty quaternions) from taking a machine
//! down:
//!
//! - **Memory.** The bytes a statement holds may not exceed [`Limits::max_memory`] (default
//!   1 GiB). They are measured twice: the polynomial storage the statement holds, counted by the
//!   exact engine itself (deterministic, and available to every user of the library), and, when
//!   the program has installed [`CountingAlloc`] as its global allocator, every byte the thread
//!   has allocated and not freed since the statement started. A process-wide total backs the
//!   per-thread count up. Large allocations are checked before they are made, so no single
//!   allocation can exceed the limit and abort the process.
//! - **Time.** A statement may run for [`Limits::max_time`] (default 10 s).
//!
//! The exact engine consults the budget at its charge points (every product) and inside long
//! loops; a statement that exceeds a limit ends with an error naming the limit, and the next
//! statement starts afresh ([`start_statement`]).
//!
//! Limits are process-wide defaults ([`set_default_limits`], what the command line sets) that a
//! thread may override ([`with_limits`]). Every count is per thread: files checked in parallel,
//! one per thread, each get their own budget.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicIsize, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The default memory limit of a statement: 1 GiB.
const DEFAULT_MAX_MEMORY: u64 = 1 << 30;
/// The default time limit of a statement: 10 s.
const DEFAULT_MAX_TIME: Duration = Duration::from_secs(10);
/// The smallest memory limit accepted: 1 MiB.
pub const MIN_MAX_MEMORY: u64 = 1 << 20;

/// The memory and time a statement may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The bytes a statement may hold.
    pub max_memory: u64,
    /// The time a statement may run.
    pub max_time: Duration,
}

impl Limits {
    /// The defaults: 1 GiB and 10 s.
    pub const DEFAULT: Limits = Limits {
        max_memory: DEFAULT_MAX_MEMORY,
        max_time: DEFAULT_MAX_TIME,
    };
}

impl Default for Limits {
    fn default() -> Self {
        Limits::DEFAULT
    }
}

/// A limit that a statement exceeded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exceeded {
    /// The memory limit, in bytes.
    Memory(u64),
    /// The time limit.
    Time(Duration),
}

impl fmt::Display for Exceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Exceeded::Memory(b) => write!(
                f,
                "the computation exceeds the memory limit of {} (set it with --max-memory)",
                format_size(*b)
            ),
            Exceeded::Time(t) => write!(
                f,
                "the statement exceeds the time limit of {} (set it with --max-seconds)",
                format_seconds(*t)
            ),
        }
    }
}

// ----- limits -----

static DEFAULT_MEMORY: AtomicU64 = AtomicU64::new(DEFAULT_MAX_MEMORY);
static DEFAULT_NANOS: AtomicU64 = AtomicU64::new(10_000_000_000);

thread_local! {
    static OVERRIDE: Cell<Option<Limits>> = const { Cell::new(None) };
}

/// Sets the limits of every thread that has not overridden them (the command line does this
/// once, before any checking).
pub fn set_default_limits(l: Limits) {
    DEFAULT_MEMORY.store(l.max_memory, Ordering::Relaxed);
    let nanos = u64::try_from(l.max_time.as_nanos()).unwrap_or(u64::MAX);
    DEFAULT_NANOS.store(nanos, Ordering::Relaxed);
}

/// The limits in force on this thread.
pub fn limits() -> Limits {
    OVERRIDE.with(|o| o.get()).unwrap_or_else(|| Limits {
        max_memory: DEFAULT_MEMORY.load(Ordering::Relaxed),
        max_time: Duration::from_nanos(DEFAULT_NANOS.load(Ordering::Relaxed)),
    })
}

/// Runs `f` with limits `l` on this thread (statements started inside `f` get them), then
/// restores the previous ones.
pub fn with_limits<R>(l: Limits, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Limits>);
    impl Drop for Restore {
        fn drop(&mut self) {
            OVERRIDE.with(|o| o.set(self.0));
        }
    }
    let _restore = Restore(OVERRIDE.with(|o| o.replace(Some(l))));
    f()
}

// ----- the time of one file -----

/// The command line's default time one file may take (`--max-seconds-per-file`): far more
/// than any lecture file needs, so that only a file with many statements each near its own
/// limit reaches it. The library sets no limit per file until [`set_default_file_limit`] or
/// [`with_file_limit`] sets one.
pub const DEFAULT_MAX_FILE_TIME: Duration = Duration::from_secs(120);

static FILE_NANOS: AtomicU64 = AtomicU64::new(u64::MAX);

thread_local! {
    static FILE_OVERRIDE: Cell<Option<Duration>> = const { Cell::new(None) };
}

/// Sets the time one file may take, for every thread that has not overridden it (the command
/// line's `--max-seconds-per-file`).
pub fn set_default_file_limit(t: Duration) {
    let nanos = u64::try_from(t.as_nanos()).unwrap_or(u64::MAX);
    FILE_NANOS.store(nanos, Ordering::Relaxed);
}

/// The time one file may take on this thread.
fn file_limit() -> Duration {
    FILE_OVERRIDE
        .with(|o| o.get())
        .unwrap_or_else(|| Duration::from_nanos(FILE_NANOS.load(Ordering::Relaxed)))
}

/// Runs `f` with the file time limit `t` on this thread (files checked inside `f` get it),
/// then restores the previous one.
pub fn with_file_limit<R>(t: Duration, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Duration>);
    impl Drop for Restore {
        fn drop(&mut self) {
            FILE_OVERRIDE.with(|o| o.set(self.0));
        }
    }
    let _restore = Restore(FILE_OVERRIDE.with(|o| o.replace(Some(t))));
    f()
}

/// The clock of one file: started when its checking starts, it says when the file's limit has
/// passed. It is read between statements, so a statement that is running when the limit
/// passes ends by its own limits, and every statement after it is an error naming the file's
/// limit.
#[derive(Clone, Copy, Debug)]
pub struct FileClock {
    limit: Duration,
    deadline: Option<Instant>,
}

impl FileClock {
    /// Starts the clock with the limit in force on this thread.
    pub fn start() -> FileClock {
        let limit = file_limit();
        FileClock {
            limit,
            deadline: Instant::now().checked_add(limit),
        }
    }

    /// The limit, once it has passed.
    pub fn exceeded(&self) -> Option<Duration> {
        match self.deadline {
            Some(d) if Instant::now() >= d => Some(self.limit),
            _ => None,
        }
    }
}

/// The message of a statement that was not checked because its file reached its time limit.
pub fn file_limit_message(limit: Duration) -> String {
    format!(
        "not checked: the file reached its time limit of {} before this statement (set it with --max-seconds-per-file)",
        format_seconds(limit)
    )
}

// ----- the counting allocator -----

/// A global allocator over the system allocator that counts the bytes each thread holds, and
/// the process as a whole. Install it in a binary with
/// `#[global_allocator] static ALLOC: quatlab::budget::CountingAlloc = quatlab::budget::CountingAlloc;`
/// to let the memory limit see every allocation, not only polynomial storage.
pub struct CountingAlloc;

static COUNTING: AtomicBool = AtomicBool::new(false);
static TOTAL: AtomicIsize = AtomicIsize::new(0);
/// A thread publishes its count to [`TOTAL`] once its change since the last publication
/// reaches this many bytes, so that small allocations touch no shared cache line.
const PUBLISH: isize = 1 << 20;

thread_local! {
    // Constant initialisers and no destructors: reading these allocates nothing, so the
    // allocator can use them, even while a thread is being torn down.
    static HEAP: Cell<isize> = const { Cell::new(0) };
    static UNPUBLISHED: Cell<isize> = const { Cell::new(0) };
    static POLY: Cell<isize> = const { Cell::new(0) };
}

#[inline]
fn note_heap(delta: isize) {
    let _ = HEAP.try_with(|h| h.set(h.get().wrapping_add(delta)));
    let publish = UNPUBLISHED
        .try_with(|u| {
            let x = u.get().wrapping_add(delta);
            if x.unsigned_abs() >= PUBLISH as usize {
                u.set(0);
                x
            } else {
                u.set(x);
                0
            }
        })
        .unwrap_or(delta);
    if publish != 0 {
        TOTAL.fetch_add(publish, Ordering::Relaxed);
    }
}

#[inline]
fn mark_counting() {
    if !COUNTING.load(Ordering::Relaxed) {
        COUNTING.store(true, Ordering::Relaxed);
    }
}

// SAFETY: every method forwards to `System` with the same arguments and only adds counting,
// which neither allocates nor touches the memory handed out.
unsafe impl GlobalAlloc for CountingAlloc {
    #[inline]
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            mark_counting();
            note_heap(layout.size() as isize);
        }
        p
    }

    #[inline]
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            mark_counting();
            note_heap(layout.size() as isize);
        }
        p
    }

    #[inline]
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        note_heap(-(layout.size() as isize));
    }

    #[inline]
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            note_heap(new_size as isize - layout.size() as isize);
        }
        p
    }
}

/// Whether [`CountingAlloc`] is the global allocator of this program.
pub fn counting() -> bool {
    COUNTING.load(Ordering::Relaxed)
}

/// The bytes this thread has allocated and not freed (allocated minus freed, so memory freed
/// by another thread than the one that allocated it shifts the two counts), when
/// [`CountingAlloc`] is installed.
pub fn thread_heap_bytes() -> Option<isize> {
    counting().then(|| HEAP.with(|h| h.get()))
}

/// The bytes the whole process holds (to within a megabyte per thread), when
/// [`CountingAlloc`] is installed.
pub fn process_heap_bytes() -> Option<isize> {
    counting().then(|| TOTAL.load(Ordering::Relaxed))
}

/// Counts polynomial storage created (positive) or dropped (negative) on this thread.
#[inline]
pub(crate) fn note_poly(delta: isize) {
    let _ = POLY.try_with(|p| p.set(p.get().wrapping_add(delta)));
}

/// The bytes of polynomial storage this thread holds.
fn thread_poly_bytes() -> isize {
    POLY.with(|p| p.get())
}

// ----- statements -----

#[derive(Clone, Copy)]
struct Statement {
    /// The statement's number on this thread (zero outside statements).
    id: u64,
    /// The limits of the statement (`None` before the first statement of the thread: then
    /// the limits in force are read at each check).
    limits: Option<Limits>,
    deadline: Option<Instant>,
    heap_base: isize,
    poly_base: isize,
}

thread_local! {
    static STATEMENT: Cell<Statement> = const {
        Cell::new(Statement {
            id: 0,
            limits: None,
            deadline: None,
            heap_base: 0,
            poly_base: 0,
        })
    };
}

thread_local! {
    static LAST_ID: Cell<u64> = const { Cell::new(0) };
}

/// Starts the budget of a new statement on this thread (ending the one before): its clock
/// starts now, and the memory it may use is counted from what the thread holds now. Returns
/// the statement's number, for [`end_statement`].
pub fn start_statement() -> u64 {
    let id = LAST_ID.with(|n| {
        let id = n.get().wrapping_add(1).max(1);
        n.set(id);
        id
    });
    let limits = limits();
    let deadline = Instant::now().checked_add(limits.max_time);
    let st = Statement {
        id,
        limits: Some(limits),
        deadline,
        heap_base: HEAP.with(|h| h.get()),
        poly_base: thread_poly_bytes(),
    };
    STATEMENT.with(|s| s.set(st));
    id
}

/// Ends statement `id` if it is the current one: computations after it have no deadline, and
/// their memory is counted from what the thread holds now.
pub fn end_statement(id: u64) {
    STATEMENT.with(|s| {
        if id != 0 && s.get().id == id {
            s.set(Statement {
                id: 0,
                limits: None,
                deadline: None,
                heap_base: HEAP.with(|h| h.get()),
                poly_base: thread_poly_bytes(),
            });
        }
    });
}

/// Whether the statement may allocate `bytes` more: the memory it holds (its polynomial
/// storage and, with [`CountingAlloc`], every allocation) plus `bytes` must stay within the
/// memory limit, and, with [`CountingAlloc`], the process as a whole within the limit times
/// the number of threads that can check files at once.
pub(crate) fn reserve(bytes: usize) -> Result<(), Exceeded> {
    let st = STATEMENT.with(|s| s.get());
    let max = st.limits.unwrap_or_else(limits).max_memory;
    let want = bytes as i128;
    let poly = (thread_poly_bytes() as i128 - st.poly_base as i128).max(0);
    let mut used = poly;
    if counting() {
        let heap = HEAP.with(|h| h.get()) as i128 - st.heap_base as i128;
        used = used.max(heap);
        let total = TOTAL.load(Ordering::Relaxed) as i128;
        // The backstop is at least the one-thread limit, so the number of threads (read from
        // the system, a few files under `/proc` and `/sys`) is only asked for above it.
        if total + want > one_thread_limit(max) as i128 && total + want > process_limit(max) as i128
        {
            return Err(Exceeded::Memory(max));
        }
    }
    if used + want > max as i128 {
        return Err(Exceeded::Memory(max));
    }
    Ok(())
}

/// The process-wide backstop: the limit of one statement times the number of threads that can
/// check files at once, plus room for what the program holds besides.
fn process_limit(max: u64) -> u64 {
    use std::sync::OnceLock;
    static THREADS: OnceLock<u64> = OnceLock::new();
    let threads =
        *THREADS.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get() as u64));
    max.saturating_mul(threads.max(1)).saturating_add(256 << 20)
}

/// [`process_limit`] for one thread, its least value.
fn one_thread_limit(max: u64) -> u64 {
    max.saturating_add(256 << 20)
}

/// Whether the statement is still within its limits (memory and time).
pub(crate) fn check() -> Result<(), Exceeded> {
    reserve(0)?;
    check_time()
}

thread_local! {
    static TICKS: Cell<u32> = const { Cell::new(0) };
}

/// Whether the statement is still within its time limit, read from the clock at every 64th
/// call: for operations too cheap to read it each time, but which a file can ask for without
/// end (arithmetic on constants in a definition doubled thirty times).
#[inline]
pub(crate) fn tick() -> Result<(), Exceeded> {
    let n = TICKS.with(|t| {
        let n = t.get().wrapping_add(1);
        t.set(n);
        n
    });
    if n.is_multiple_of(64) {
        check_time()
    } else {
        Ok(())
    }
}

/// Whether the statement is still within its time limit.
pub(crate) fn check_time() -> Result<(), Exceeded> {
    let st = STATEMENT.with(|s| s.get());
    if let (Some(deadline), Some(l)) = (st.deadline, st.limits) {
        if Instant::now() >= deadline {
            return Err(Exceeded::Time(l.max_time));
        }
    }
    Ok(())
}

// ----- sizes and durations for people -----

/// Why a command-line limit does not parse; each variant holds the text as written, and its
/// `Display` is the message for the user.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LimitError {
    /// Neither bytes nor a number with a unit.
    NotASize(String),
    /// A size beyond `u64`.
    SizeTooLarge(String),
    /// A memory limit below [`MIN_MAX_MEMORY`].
    SizeTooSmall(String),
    /// Not a number.
    NotSeconds(String),
    /// Zero, negative or NaN.
    SecondsNotPositive(String),
    /// Beyond what a duration holds.
    SecondsTooLarge(String),
}

impl fmt::Display for LimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LimitError::NotASize(s) => write!(
                f,
                "`{s}` is not a size: write bytes, or a number with K, M, G or T (512M, 2G)"
            ),
            LimitError::SizeTooLarge(s) => write!(f, "`{s}` is too large a size"),
            LimitError::SizeTooSmall(s) => write!(
                f,
                "`{s}` is too small a memory limit: the least is {}",
                format_size(MIN_MAX_MEMORY)
            ),
            LimitError::NotSeconds(s) => write!(f, "`{s}` is not a number of seconds"),
            LimitError::SecondsNotPositive(s) => {
                write!(f, "the time limit must be positive, not `{s}`")
            }
            LimitError::SecondsTooLarge(s) => write!(f, "`{s}` is too large a time limit"),
        }
    }
}

impl std::error::Error for LimitError {}

/// Parses a size: bytes (`1073741824`), or a number with a binary suffix `K`, `M`, `G`, `T`
/// (`512M`, `1.5G`; `KiB`, `MB` and lower case are accepted too, all meaning powers of 1024).
pub fn parse_size(s: &str) -> Result<u64, LimitError> {
    let t = s.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let unit = unit.trim().to_ascii_lowercase();
    let shift = match unit.as_str() {
        "" | "b" => 0,
        "k" | "kb" | "kib" => 10,
        "m" | "mb" | "mib" => 20,
        "g" | "gb" | "gib" => 30,
        "t" | "tb" | "tib" => 40,
        _ => return Err(LimitError::NotASize(s.to_string())),
    };
    let x: f64 = num
        .parse()
        .map_err(|_| LimitError::NotASize(s.to_string()))?;
    let bytes = x * (1u64 << shift) as f64;
    if !bytes.is_finite() || bytes >= u64::MAX as f64 {
        return Err(LimitError::SizeTooLarge(s.to_string()));
    }
    let bytes = bytes.round() as u64;
    if bytes < MIN_MAX_MEMORY {
        return Err(LimitError::SizeTooSmall(s.to_string()));
    }
    Ok(bytes)
}

/// Parses a positive number of seconds (`10`, `2.5`).
pub fn parse_seconds(s: &str) -> Result<Duration, LimitError> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| LimitError::NotSeconds(s.to_string()))?;
    if x.is_nan() || x <= 0.0 {
        return Err(LimitError::SecondsNotPositive(s.to_string()));
    }
    Duration::try_from_secs_f64(x).map_err(|_| LimitError::SecondsTooLarge(s.to_string()))
}

/// A size as people write it: `1 GiB`, `512 MiB`, `1536 KiB`, `1000 bytes`.
fn format_size(b: u64) -> String {
    for (shift, unit) in [(40, "TiB"), (30, "GiB"), (20, "MiB"), (10, "KiB")] {
        let u = 1u64 << shift;
        if b >= u && b.is_multiple_of(u) {
            return format!("{} {unit}", b / u);
        }
    }
    for (shift, unit) in [(40, "TiB"), (30, "GiB"), (20, "MiB"), (10, "KiB")] {
        let u = 1u64 << shift;
        if b >= u {
            return format!("{:.1} {unit}", b as f64 / u as f64);
        }
    }
    format!("{b} bytes")
}

/// A duration as people write it: `10 s`, `2.5 s`, `0.25 s`.
fn format_seconds(t: Duration) -> String {
    let s = t.as_secs_f64();
    if t.subsec_nanos() == 0 {
        format!("{} s", t.as_secs())
    } else {
        let mut x = format!("{s:.3}");
        while x.ends_with('0') {
            x.pop();
        }
        format!("{x} s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_print() {
        assert_eq!(parse_size("512M"), Ok(512 << 20));
        assert_eq!(parse_size("2G"), Ok(2 << 30));
        assert_eq!(parse_size("2g"), Ok(2 << 30));
        assert_eq!(parse_size("1.5GiB"), Ok(3 << 29));
        assert_eq!(parse_size("1073741824"), Ok(1 << 30));
        assert_eq!(parse_size(" 64 MB "), Ok(64 << 20));
        assert!(parse_size("12 parsecs").is_err());
        assert!(parse_size("").is_err());
        assert!(parse_size("-1G").is_err());
        assert!(parse_size("1K").is_err(), "below the least limit");
        assert!(parse_size("1e30").is_err());
        assert_eq!(format_size(1 << 30), "1 GiB");
        assert_eq!(format_size(512 << 20), "512 MiB");
        assert_eq!(format_size(3 << 29), "1536 MiB");
        assert_eq!(format_size((1 << 30) + 1), "1.0 GiB");
        assert_eq!(format_size(1000), "1000 bytes");
    }

    #[test]
    fn a_limit_that_does_not_parse_says_why() {
        let msg = |r: Result<u64, LimitError>| r.map_err(|e| e.to_string()).unwrap_err();
        assert_eq!(
            parse_size("12 parsecs"),
            Err(LimitError::NotASize("12 parsecs".into()))
        );
        assert_eq!(
            msg(parse_size("1.2.3G")),
            "`1.2.3G` is not a size: write bytes, or a number with K, M, G or T (512M, 2G)"
        );
        assert_eq!(
            msg(parse_size("1e30")),
            "`1e30` is not a size: write bytes, or a number with K, M, G or T (512M, 2G)"
        );
        assert_eq!(
            msg(parse_size("99999999T")),
            "`99999999T` is too large a size"
        );
        assert_eq!(
            msg(parse_size("1K")),
            format!(
                "`1K` is too small a memory limit: the least is {}",
                format_size(MIN_MAX_MEMORY)
            )
        );
        let msg = |r: Result<Duration, LimitError>| r.map_err(|e| e.to_string()).unwrap_err();
        assert_eq!(
            msg(parse_seconds("soon")),
            "`soon` is not a number of seconds"
        );
        assert_eq!(
            msg(parse_seconds("-3")),
            "the time limit must be positive, not `-3`"
        );
        assert_eq!(msg(parse_seconds("inf")), "`inf` is too large a time limit");
    }

    #[test]
    fn seconds_parse_and_print() {
        assert_eq!(parse_seconds("10"), Ok(Duration::from_secs(10)));
        assert_eq!(parse_seconds("2.5"), Ok(Duration::from_millis(2500)));
        assert!(parse_seconds("0").is_err());
        assert!(parse_seconds("-3").is_err());
        assert!(parse_seconds("NaN").is_err());
        assert!(parse_seconds("inf").is_err());
        assert!(parse_seconds("soon").is_err());
        assert_eq!(format_seconds(Duration::from_secs(10)), "10 s");
        assert_eq!(format_seconds(Duration::from_millis(2500)), "2.5 s");
        assert_eq!(format_seconds(Duration::from_millis(250)), "0.25 s");
    }

    #[test]
    fn a_statement_has_a_deadline_and_a_memory_allowance() {
        let l = Limits {
            max_memory: 2 << 20,
            max_time: Duration::from_millis(30),
        };
        with_limits(l, || {
            let first = start_statement();
            assert_eq!(check(), Ok(()));
            assert_eq!(reserve(1 << 20), Ok(()));
            assert_eq!(reserve(3 << 20), Err(Exceeded::Memory(2 << 20)));
            // Polynomial storage counts against the statement.
            note_poly(3 << 20);
            assert_eq!(check(), Err(Exceeded::Memory(2 << 20)));
            note_poly(-(3 << 20));
            assert_eq!(check(), Ok(()));
            std::thread::sleep(Duration::from_millis(40));
            assert_eq!(check(), Err(Exceeded::Time(Duration::from_millis(30))));
            // The next statement starts afresh; ending a statement that is over already
            // changes nothing.
            let second = start_statement();
            assert_eq!(check(), Ok(()));
            end_statement(first);
            std::thread::sleep(Duration::from_millis(40));
            assert_eq!(check(), Err(Exceeded::Time(Duration::from_millis(30))));
            // Outside a statement there is no deadline.
            end_statement(second);
            assert_eq!(check(), Ok(()));
        });
        assert_eq!(limits(), Limits::DEFAULT);
    }

    #[test]
    fn messages_name_the_limit_and_the_flag() {
        let m = Exceeded::Memory(1 << 30).to_string();
        assert!(m.contains("1 GiB") && m.contains("--max-memory"), "{m}");
        let t = Exceeded::Time(Duration::from_secs(10)).to_string();
        assert!(t.contains("10 s") && t.contains("--max-seconds"), "{t}");
    }
}
