//! Runs one hostile case through the `drivec` binary in a fresh directory and checks the
//! promises every run keeps, whatever the input: no panic, no crash by signal, no hang, the
//! expected exit code, a diagnostic code on every failure, and no file changed, created or
//! left half-written except the outputs the case names.
//!
//! `DRIVEC_BIN=/path/to/drivec` runs the suite against another binary (an older build, to
//! count what it breaks); `HOSTILE_VERBOSE=1` prints each case's outcome.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The classes of the hostile suite, as issue 13 groups them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Class {
    /// Outputs that would replace an input, or be left half-written.
    Files,
    /// Panics, stack overflows, hangs, write failures.
    Crash,
    /// Failures without a code or naming the wrong cause.
    Codes,
    /// Models that cannot be built, accepted today.
    Reject,
    /// Odd characters, line endings and big inputs.
    Text,
    /// Numerics that fail silently.
    Numerics,
}

/// Where the binary's stdout goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stdout {
    Captured,
    /// `/dev/full`: every write fails with "no space left on device".
    Full,
    /// A pipe closed after its first line, as `| head -1` does.
    ClosedAfterFirstLine,
}

/// What to create in the case's directory before the run.
enum Setup {
    File(String, Vec<u8>),
    Dir(String),
    Fifo(String),
    Symlink(String, String),
    Hardlink(String, String),
    Sparse(String, u64),
}

type Extra = Box<dyn Fn(&Outcome) -> Result<(), String> + Send + Sync>;

pub struct Case {
    pub name: String,
    pub class: Class,
    setup: Vec<Setup>,
    args: Vec<String>,
    stdout: Stdout,
    stderr_full: bool,
    exit: Option<i32>,
    code: Option<String>,
    outputs: Vec<String>,
    required: Vec<String>,
    timeout: Duration,
    max_stderr: usize,
    extra: Vec<Extra>,
}

/// What a run gave.
pub struct Outcome {
    pub exit: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub elapsed: Duration,
    pub dir: PathBuf,
}

impl Case {
    pub fn new(class: Class, name: impl Into<String>) -> Case {
        Case {
            name: name.into(),
            class,
            setup: Vec::new(),
            args: Vec::new(),
            stdout: Stdout::Captured,
            stderr_full: false,
            exit: None,
            code: None,
            outputs: Vec::new(),
            required: Vec::new(),
            timeout: Duration::from_secs(30),
            max_stderr: 1 << 20,
            extra: Vec::new(),
        }
    }

    /// A file in the case's directory (parents created).
    pub fn file(mut self, path: &str, contents: impl AsRef<[u8]>) -> Case {
        self.setup
            .push(Setup::File(path.into(), contents.as_ref().to_vec()));
        self
    }

    /// A directory in the case's directory.
    pub fn dir(mut self, path: &str) -> Case {
        self.setup.push(Setup::Dir(path.into()));
        self
    }

    /// A named pipe nobody writes to.
    pub fn fifo(mut self, path: &str) -> Case {
        self.setup.push(Setup::Fifo(path.into()));
        self
    }

    /// `link` pointing at `target`.
    pub fn symlink(mut self, link: &str, target: &str) -> Case {
        self.setup.push(Setup::Symlink(link.into(), target.into()));
        self
    }

    /// `link` as a second name of the existing file `target`.
    pub fn hardlink(mut self, link: &str, target: &str) -> Case {
        self.setup.push(Setup::Hardlink(link.into(), target.into()));
        self
    }

    /// A file of `len` bytes that takes no disk space (all zeros).
    pub fn sparse(mut self, path: &str, len: u64) -> Case {
        self.setup.push(Setup::Sparse(path.into(), len));
        self
    }

    /// The command line after `drivec`, split on spaces; `{dir}` stands for the case's
    /// directory.
    pub fn args(mut self, line: &str) -> Case {
        self.args = line.split_whitespace().map(String::from).collect();
        self
    }

    /// The command line after `drivec`, one argument each.
    pub fn argv(mut self, args: &[&str]) -> Case {
        self.args = args.iter().map(|a| a.to_string()).collect();
        self
    }

    pub fn stdout(mut self, s: Stdout) -> Case {
        self.stdout = s;
        self
    }

    /// Stderr to `/dev/full`: nothing the run says there can be written.
    pub fn stderr_full(mut self) -> Case {
        self.stderr_full = true;
        self
    }

    pub fn exit(mut self, code: i32) -> Case {
        self.exit = Some(code);
        self
    }

    /// A diagnostic code that the output must name (`[E0105]` or `"code":"E0105"`).
    pub fn code(mut self, code: &str) -> Case {
        self.code = Some(code.into());
        self
    }

    /// A file the run may create or change.
    pub fn output(mut self, path: &str) -> Case {
        self.outputs.push(path.into());
        self
    }

    /// A file the run must create (and may change).
    pub fn writes(mut self, path: &str) -> Case {
        self.outputs.push(path.into());
        self.required.push(path.into());
        self
    }

    pub fn timeout(mut self, secs: u64) -> Case {
        self.timeout = Duration::from_secs(secs);
        self
    }

    /// The most stderr the run may print, in bytes.
    pub fn max_stderr(mut self, bytes: usize) -> Case {
        self.max_stderr = bytes;
        self
    }

    /// A check of its own on the outcome.
    pub fn check(
        mut self,
        f: impl Fn(&Outcome) -> Result<(), String> + Send + Sync + 'static,
    ) -> Case {
        self.extra.push(Box::new(f));
        self
    }

    /// Requires the text on stderr.
    pub fn stderr_has(self, text: &'static str) -> Case {
        self.check(move |o| {
            if o.stderr.contains(text) {
                Ok(())
            } else {
                Err(format!("stderr lacks {text:?}"))
            }
        })
    }

    /// Forbids the text on stderr.
    pub fn stderr_lacks(self, text: &'static str) -> Case {
        self.check(move |o| {
            if o.stderr.contains(text) {
                Err(format!("stderr has {text:?}"))
            } else {
                Ok(())
            }
        })
    }

    /// Requires the text on stdout.
    pub fn stdout_has(self, text: &'static str) -> Case {
        self.check(move |o| {
            if o.stdout.contains(text) {
                Ok(())
            } else {
                Err(format!("stdout lacks {text:?}"))
            }
        })
    }
}

fn binary() -> PathBuf {
    std::env::var_os("DRIVEC_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_drivec")))
}

static SERIAL: AtomicUsize = AtomicUsize::new(0);

fn fresh_dir(name: &str) -> PathBuf {
    let slug: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .take(40)
        .collect();
    let dir = std::env::temp_dir().join(format!(
        "drivec-hostile-{}-{}-{slug}",
        std::process::id(),
        SERIAL.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary directory");
    dir
}

/// Every file and directory under `dir` with its contents (`None` for a directory or a pipe).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            let rel = p.strip_prefix(dir).unwrap_or(&p).to_path_buf();
            let Ok(meta) = std::fs::symlink_metadata(&p) else {
                continue;
            };
            if meta.is_dir() {
                stack.push(p);
                out.insert(rel, None);
            } else if meta.is_file() && meta.len() > 16 << 20 {
                // A big (sparse) input: its length and time stand for its bytes.
                let stamp = format!("{} bytes, modified {:?}", meta.len(), meta.modified().ok());
                out.insert(rel, Some(stamp.into_bytes()));
            } else if meta.is_file() {
                out.insert(rel, Some(std::fs::read(&p).unwrap_or_default()));
            } else {
                out.insert(rel, None);
            }
        }
    }
    out
}

fn prepare(case: &Case, dir: &Path) {
    for s in &case.setup {
        match s {
            Setup::File(p, bytes) => {
                let path = dir.join(p);
                if let Some(parent) = path.parent() {
                    std::fs::create_dir_all(parent).expect("parent directory");
                }
                std::fs::write(&path, bytes).expect("case file");
            }
            Setup::Dir(p) => std::fs::create_dir_all(dir.join(p)).expect("case directory"),
            Setup::Fifo(p) => {
                let ok = Command::new("mkfifo")
                    .arg(dir.join(p))
                    .status()
                    .is_ok_and(|s| s.success());
                assert!(ok, "mkfifo {p}");
            }
            Setup::Symlink(link, target) => {
                std::os::unix::fs::symlink(target, dir.join(link)).expect("symlink")
            }
            Setup::Hardlink(link, target) => {
                std::fs::hard_link(dir.join(target), dir.join(link)).expect("hard link")
            }
            Setup::Sparse(p, len) => std::fs::File::create(dir.join(p))
                .and_then(|f| f.set_len(*len))
                .expect("sparse file"),
        }
    }
}

/// Runs the binary; `None` as exit code when it was killed (by a signal or the timeout).
fn run(case: &Case, dir: &Path) -> (Outcome, bool) {
    let mut cmd = Command::new(binary());
    let dir_text = dir.to_string_lossy();
    cmd.args(case.args.iter().map(|a| a.replace("{dir}", &dir_text)))
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null());
    let dev_full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full")
    };
    if case.stderr_full {
        cmd.stderr(dev_full());
    } else {
        cmd.stderr(Stdio::piped());
    }
    match case.stdout {
        Stdout::Captured | Stdout::ClosedAfterFirstLine => {
            cmd.stdout(Stdio::piped());
        }
        Stdout::Full => {
            cmd.stdout(dev_full());
        }
    }
    let start = Instant::now();
    let mut child = cmd.spawn().expect("the drivec binary runs");
    let stderr_reader = child
        .stderr
        .take()
        .map(|pipe| std::thread::spawn(move || read_capped(pipe, 64 << 20)));
    let stdout_reader = child.stdout.take().map(|mut pipe| {
        let close_early = case.stdout == Stdout::ClosedAfterFirstLine;
        std::thread::spawn(move || {
            if close_early {
                let mut line = Vec::new();
                let mut byte = [0u8; 1];
                while let Ok(1) = pipe.read(&mut byte) {
                    line.push(byte[0]);
                    if byte[0] == b'\n' {
                        break;
                    }
                }
                drop(pipe);
                String::from_utf8_lossy(&line).into_owned()
            } else {
                read_capped(pipe, 64 << 20)
            }
        })
    });
    let mut timed_out = false;
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) if start.elapsed() > case.timeout => {
                let _ = child.kill();
                timed_out = true;
                break child.wait().ok();
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let elapsed = start.elapsed();
    let stdout = stdout_reader
        .map(|h| h.join().unwrap_or_default())
        .unwrap_or_default();
    let stderr = stderr_reader
        .map(|h| h.join().unwrap_or_default())
        .unwrap_or_default();
    let outcome = Outcome {
        exit: if timed_out {
            None
        } else {
            status.and_then(|s| s.code())
        },
        stdout,
        stderr,
        elapsed,
        dir: dir.to_path_buf(),
    };
    (outcome, timed_out)
}

fn read_capped(mut r: impl Read, cap: usize) -> String {
    let mut buf = Vec::new();
    let mut chunk = [0u8; 65536];
    loop {
        match r.read(&mut chunk) {
            Ok(0) | Err(_) => break,
            Ok(n) => {
                if buf.len() < cap {
                    buf.extend_from_slice(&chunk[..n]);
                }
            }
        }
    }
    String::from_utf8_lossy(&buf).into_owned()
}

fn names_code(o: &Outcome, code: &str) -> bool {
    let bracketed = format!("[{code}]");
    let json = format!("\"code\":\"{code}\"");
    [&o.stdout, &o.stderr]
        .iter()
        .any(|s| s.contains(&bracketed) || s.contains(&json))
}

/// Any `[E....]` / `[W....]` or JSON `"code":"E...."` in the output.
fn names_any_code(o: &Outcome) -> bool {
    let has = |s: &str| {
        s.match_indices('[').any(|(i, _)| {
            let rest = &s.as_bytes()[i + 1..];
            rest.len() >= 6
                && rest[0] == b'E'
                && rest[1..5].iter().all(u8::is_ascii_digit)
                && rest[5] == b']'
        }) || s.contains("\"code\":\"E")
    };
    has(&o.stdout) || has(&o.stderr)
}

/// Runs one case; the reasons it failed, if any.
pub fn run_case(case: &Case) -> Vec<String> {
    let dir = fresh_dir(&case.name);
    prepare(case, &dir);
    let before = snapshot(&dir);
    let (o, timed_out) = run(case, &dir);
    let after = snapshot(&dir);
    let mut why = Vec::new();
    if timed_out {
        why.push(format!("hang: killed after {:?}", case.timeout));
    } else if o.exit.is_none() {
        why.push("killed by a signal (a stack overflow aborts)".to_string());
    }
    if o.exit == Some(101) || o.stderr.contains("panicked at") {
        why.push("panic".to_string());
    }
    if o.stderr.contains("has overflowed its stack") {
        why.push("stack overflow".to_string());
    }
    if let (Some(want), Some(got)) = (case.exit, o.exit) {
        if want != got {
            why.push(format!("exit {got}, expected {want}"));
        }
    }
    if let Some(code) = &case.code {
        if !names_code(&o, code) {
            why.push(format!("no {code} in the output"));
        }
    }
    if o.exit == Some(1) && !case.stderr_full && !names_any_code(&o) {
        why.push("exit 1 without a diagnostic code".to_string());
    }
    if o.stderr.len() > case.max_stderr {
        why.push(format!(
            "{} bytes on stderr, at most {}",
            o.stderr.len(),
            case.max_stderr
        ));
    }
    let allowed = |p: &Path| case.outputs.iter().any(|a| Path::new(a) == p);
    for (path, contents) in &before {
        match after.get(path) {
            None if !allowed(path) => why.push(format!("{} was removed", path.display())),
            Some(now) if now != contents && !allowed(path) => {
                why.push(format!("{} was changed", path.display()))
            }
            _ => {}
        }
    }
    for (path, contents) in &after {
        if before.contains_key(path) {
            continue;
        }
        let name = path.to_string_lossy();
        if name.ends_with(".tmp") {
            why.push(format!("{name} left behind"));
        } else if contents.is_some() && !allowed(path) {
            why.push(format!("{name} was created"));
        }
    }
    if o.exit == Some(0) {
        for r in &case.required {
            if !matches!(after.get(Path::new(r)), Some(Some(_))) {
                why.push(format!("{r} was not written"));
            }
        }
    }
    for f in &case.extra {
        if let Err(e) = f(&o) {
            why.push(e);
        }
    }
    if std::env::var_os("HOSTILE_VERBOSE").is_some() {
        eprintln!(
            "[{:?}] {}: exit {:?} in {:.2?}{}",
            case.class,
            case.name,
            o.exit,
            o.elapsed,
            if why.is_empty() {
                String::new()
            } else {
                format!(" FAILED: {}", why.join("; "))
            }
        );
    }
    if why.is_empty() {
        let _ = std::fs::remove_dir_all(&dir);
    } else {
        let tail: String = o.stderr.chars().take(600).collect();
        why.push(format!("stderr begins: {tail}"));
    }
    why
}

/// Runs every case (on as many threads as the machine has), prints a count per class and
/// fails listing every case that broke a promise. Fails on an empty list too.
pub fn run_all(cases: Vec<Case>) {
    assert!(!cases.is_empty(), "no cases to run");
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next = AtomicUsize::new(0);
    let results: Vec<(usize, Vec<String>)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(case) = cases.get(i) else { break };
                        mine.push((i, run_case(case)));
                    }
                    mine
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("a case runner"))
            .collect()
    });
    let mut per_class: BTreeMap<Class, (usize, usize)> = BTreeMap::new();
    let mut failures = Vec::new();
    for (i, why) in &results {
        let case = &cases[*i];
        let e = per_class.entry(case.class).or_default();
        e.0 += 1;
        if !why.is_empty() {
            e.1 += 1;
            failures.push(format!(
                "{} ({:?}):\n    {}",
                case.name,
                case.class,
                why.join("\n    ")
            ));
        }
    }
    assert_eq!(results.len(), cases.len(), "every case ran");
    let mut summary = String::new();
    for (class, (n, failed)) in &per_class {
        summary.push_str(&format!("{class:?}: {n} cases, {failed} failed\n"));
    }
    eprint!("{summary}");
    failures.sort();
    assert!(
        failures.is_empty(),
        "{} of {} hostile cases broke a promise:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// Writes `text` to a string buffer `n` times: the building block of big inputs.
pub fn repeat(text: &str, n: usize) -> String {
    let mut s = String::with_capacity(text.len() * n);
    for _ in 0..n {
        s.push_str(text);
    }
    s
}
