//! Files in and out, so that no run loses a file.
//!
//! - Inputs are read only when they are regular files of a sane size: a named pipe would
//!   block forever, `/dev/zero` would never end.
//! - Outputs are checked before any computation: none may resolve to an input (by canonical
//!   path, and by device and inode where it exists, which catches hard links), none may be
//!   named twice, none may be a directory or lie below a file.
//! - Outputs are written as a set: every file goes to a temporary beside its place first; only
//!   when all are written are they renamed into place, each old file kept as a hard link until
//!   the whole set is in. A failure at any point leaves the old files and no new ones.
//! - Standard output: a write failure is exit 2 with a message; a closed pipe (`| head -1`)
//!   ends the run quietly, as other Unix tools do.

use super::{shown, Stop};
use std::io::{Read, Write};
use std::path::{Component, Path, PathBuf};

/// The largest input read. A drive of 200,000 elements is about 30 MB of text.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// A file the run reads: where it is, and what it is on disk.
#[derive(Clone, Debug)]
pub struct Input {
    pub path: PathBuf,
    canonical: PathBuf,
    identity: Option<(u64, u64)>,
}

/// Reads an input (`what` names it in messages: "the model", "the overlay").
pub fn read_input(path: &Path, what: &str) -> Result<(Input, Vec<u8>), Stop> {
    let fail = |why: String| {
        say!("error: cannot read {what} {}: {why}", shown(path));
        Stop::USAGE
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if !meta.is_file() {
        return Err(fail(format!(
            "it is {}, not a regular file",
            file_kind(&meta)
        )));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(fail(format!(
            "it holds {} bytes, more than the {} MiB drivec reads",
            meta.len(),
            MAX_INPUT_BYTES >> 20
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(e.to_string()))?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(fail(format!(
            "it grew past the {} MiB drivec reads while it was read",
            MAX_INPUT_BYTES >> 20
        )));
    }
    let input = Input {
        path: path.to_path_buf(),
        canonical: std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
        identity: identity(&meta),
    };
    Ok((input, bytes))
}

fn file_kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a named pipe"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

fn identity(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((meta.dev(), meta.ino()))
}

/// Something that writes one output file.
pub type Writer<'a> = Box<dyn Fn(&mut dyn Write) -> std::io::Result<()> + 'a>;

/// `path` made absolute, with `.` and `..` resolved through what exists (symbolic links
/// followed) and lexically below that.
fn resolve(path: &Path) -> PathBuf {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|d| d.join(path))
            .unwrap_or_else(|_| path.to_path_buf())
    };
    let mut existing = absolute.clone();
    let mut rest = Vec::new();
    loop {
        if let Ok(c) = std::fs::canonicalize(&existing) {
            existing = c;
            break;
        }
        match (existing.file_name(), existing.parent()) {
            (Some(name), Some(parent)) => {
                rest.push(name.to_os_string());
                existing = parent.to_path_buf();
            }
            _ => break,
        }
    }
    for part in rest.iter().rev() {
        for c in Path::new(part).components() {
            match c {
                Component::ParentDir => {
                    existing.pop();
                }
                Component::CurDir => {}
                other => existing.push(other),
            }
        }
    }
    existing
}

/// Checks that `outputs` can be written without touching `inputs`; before any computation.
pub fn check_outputs(inputs: &[&Input], outputs: &[PathBuf]) -> Result<(), Stop> {
    let refuse = |out: &Path, why: String| {
        say!("error: will not write {}: {why}", shown(out));
        Stop::USAGE
    };
    let mut resolved: Vec<PathBuf> = Vec::new();
    for out in outputs {
        let ends_in_name = matches!(out.components().next_back(), Some(Component::Normal(_)))
            && !out.as_os_str().to_string_lossy().ends_with('/');
        if !ends_in_name {
            return Err(refuse(out, "it does not end in a file name".into()));
        }
        let r = resolve(out);
        if let Some(input) = inputs.iter().find(|i| i.canonical == r) {
            return Err(refuse(
                out,
                format!(
                    "it is the input {}; choose another name",
                    shown(&input.path)
                ),
            ));
        }
        if let Ok(meta) = std::fs::metadata(out) {
            if let Some(input) = inputs
                .iter()
                .find(|i| i.identity.is_some() && i.identity == identity(&meta))
            {
                return Err(refuse(
                    out,
                    format!(
                        "it is another name of the input {}; choose another name",
                        shown(&input.path)
                    ),
                ));
            }
            if !meta.is_file() {
                return Err(refuse(out, format!("it is {}", file_kind(&meta))));
            }
        }
        if let Some(blocker) = non_directory_ancestor(out) {
            return Err(refuse(
                out,
                format!("{} is not a directory", shown(&blocker)),
            ));
        }
        if let Some(k) = resolved.iter().position(|p| *p == r) {
            return Err(refuse(
                out,
                format!(
                    "it is also another output of this run ({}); give them different names",
                    shown(&outputs[k])
                ),
            ));
        }
        resolved.push(r);
    }
    Ok(())
}

/// The first ancestor of `path` that exists and is not a directory.
fn non_directory_ancestor(path: &Path) -> Option<PathBuf> {
    let mut a = path.parent();
    while let Some(p) = a {
        if p.as_os_str().is_empty() {
            return None;
        }
        if let Ok(meta) = std::fs::metadata(p) {
            return (!meta.is_dir()).then(|| p.to_path_buf());
        }
        a = p.parent();
    }
    None
}

/// What a partly written set has done so far, to undo.
#[derive(Default)]
struct Undo {
    created_dirs: Vec<PathBuf>,
    temporaries: Vec<PathBuf>,
    /// Final paths renamed into place, with the hard link keeping the old file, if any.
    placed: Vec<(PathBuf, Option<PathBuf>)>,
    backups: Vec<PathBuf>,
}

impl Undo {
    fn roll_back(self) {
        for (path, backup) in self.placed.iter().rev() {
            match backup {
                Some(b) => {
                    let _ = std::fs::rename(b, path);
                }
                None => {
                    let _ = std::fs::remove_file(path);
                }
            }
        }
        for t in &self.temporaries {
            let _ = std::fs::remove_file(t);
        }
        for b in &self.backups {
            let _ = std::fs::remove_file(b);
        }
        for d in self.created_dirs.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
    }
}

/// `dir/.name.drivec-PID.what`: beside its file (so the rename stays on one file system), and
/// named so that no output or input can be it.
fn sibling(path: &Path, what: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.drivec-{}.{what}", std::process::id()))
}

/// Creates the missing directories above `path`, recording them.
fn create_parents(path: &Path, undo: &mut Undo) -> std::io::Result<()> {
    let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) else {
        return Ok(());
    };
    let mut missing = Vec::new();
    let mut a = Some(parent);
    while let Some(p) = a.filter(|p| !p.as_os_str().is_empty() && !p.exists()) {
        missing.push(p.to_path_buf());
        a = p.parent();
    }
    for d in missing.into_iter().rev() {
        std::fs::create_dir(&d)?;
        undo.created_dirs.push(d);
    }
    Ok(())
}

fn write_temporary(tmp: &Path, write: &Writer<'_>) -> std::io::Result<()> {
    let file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(tmp)?;
    let mut w = std::io::BufWriter::new(file);
    write(&mut w)?;
    w.flush()
}

/// Writes every file or none (see the module's documentation); exit 2 on failure, naming the
/// file.
pub fn write_set(inputs: &[&Input], files: Vec<(PathBuf, Writer<'_>)>) -> Result<(), Stop> {
    let paths: Vec<PathBuf> = files.iter().map(|(p, _)| p.clone()).collect();
    check_outputs(inputs, &paths)?;
    let mut undo = Undo::default();
    let fail = |undo: Undo, path: &Path, e: std::io::Error| {
        undo.roll_back();
        say!(
            "error: cannot write {}: {e}; no output was written",
            shown(path)
        );
        Stop::USAGE
    };
    let mut staged = Vec::new();
    for (path, write) in &files {
        if let Err(e) = create_parents(path, &mut undo) {
            return Err(fail(undo, path, e));
        }
        let tmp = sibling(path, "tmp");
        let result = write_temporary(&tmp, write);
        undo.temporaries.push(tmp.clone());
        if let Err(e) = result {
            return Err(fail(undo, path, e));
        }
        staged.push((path, tmp));
    }
    for (path, tmp) in staged {
        let backup = if path.exists() {
            let b = sibling(path, "old");
            if let Err(e) =
                std::fs::hard_link(path, &b).or_else(|_| std::fs::copy(path, &b).map(|_| ()))
            {
                return Err(fail(undo, path, e));
            }
            undo.backups.push(b.clone());
            Some(b)
        } else {
            None
        };
        if let Err(e) = std::fs::rename(&tmp, path) {
            return Err(fail(undo, path, e));
        }
        undo.temporaries.retain(|t| *t != tmp);
        undo.placed.push((path.clone(), backup));
    }
    for b in &undo.backups {
        let _ = std::fs::remove_file(b);
    }
    Ok(())
}

/// [`check_outputs`] of the paths of a plan: each output with the part of the result it holds.
pub fn check_planned<K>(inputs: &[&Input], planned: &[(PathBuf, K)]) -> Result<(), Stop> {
    let paths: Vec<PathBuf> = planned.iter().map(|(p, _)| p.clone()).collect();
    check_outputs(inputs, &paths)
}

/// [`write_set`] of a plan, `writer` giving each part's writer.
pub fn write_planned<'a, K>(
    inputs: &[&Input],
    planned: Vec<(PathBuf, K)>,
    writer: impl Fn(K) -> Writer<'a>,
) -> Result<(), Stop> {
    write_set(
        inputs,
        planned.into_iter().map(|(p, k)| (p, writer(k))).collect(),
    )
}

/// Writes to standard output: exit 2 when it cannot take the text, a quiet end when it is a
/// closed pipe.
pub fn print(f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), Stop> {
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    f(&mut out).and_then(|_| out.flush()).map_err(stdout_failed)
}

/// The exit for a failed write to standard output.
pub fn stdout_failed(e: std::io::Error) -> Stop {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return Stop::QUIET;
    }
    say!("error: cannot write to standard output: {e}");
    Stop::USAGE
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("drivec-io-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn text(s: &'static str) -> Writer<'static> {
        Box::new(move |w: &mut dyn Write| w.write_all(s.as_bytes()))
    }

    #[test]
    fn a_failing_writer_leaves_the_old_files_and_no_new_ones() {
        let d = scratch("writer");
        std::fs::write(d.join("a.csv"), "old a").unwrap();
        let failing: Writer<'static> =
            Box::new(|_: &mut dyn Write| Err(std::io::Error::other("disk full")));
        let files = vec![
            (d.join("a.csv"), text("new a")),
            (d.join("b.csv"), text("new b")),
            (d.join("c.csv"), failing),
        ];
        assert_eq!(write_set(&[], files), Err(Stop::USAGE));
        assert_eq!(listing(&d), ["a.csv"]);
        assert_eq!(std::fs::read_to_string(d.join("a.csv")).unwrap(), "old a");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_failing_rename_puts_the_old_files_back() {
        let d = scratch("rename");
        std::fs::write(d.join("a.csv"), "old a").unwrap();
        let blocker = d.join("b.csv");
        // Written last, it makes the second file's place a directory before the renames.
        let sneaky: Writer<'static> = Box::new(move |w: &mut dyn Write| {
            std::fs::create_dir(&blocker)?;
            w.write_all(b"new c")
        });
        let files = vec![
            (d.join("a.csv"), text("new a")),
            (d.join("b.csv"), text("new b")),
            (d.join("c.csv"), sneaky),
        ];
        assert_eq!(write_set(&[], files), Err(Stop::USAGE));
        assert_eq!(listing(&d), ["a.csv", "b.csv"]);
        assert!(d.join("b.csv").is_dir());
        assert_eq!(std::fs::read_to_string(d.join("a.csv")).unwrap(), "old a");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_whole_set_replaces_the_old_files_and_creates_its_directories() {
        let d = scratch("whole");
        std::fs::write(d.join("a.csv"), "old a").unwrap();
        let files = vec![
            (d.join("a.csv"), text("new a")),
            (d.join("run/deep/b.csv"), text("new b")),
        ];
        assert_eq!(write_set(&[], files), Ok(()));
        assert_eq!(listing(&d), ["a.csv", "run"]);
        assert_eq!(std::fs::read_to_string(d.join("a.csv")).unwrap(), "new a");
        assert_eq!(
            std::fs::read_to_string(d.join("run/deep/b.csv")).unwrap(),
            "new b"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_failed_set_removes_the_directories_it_created() {
        let d = scratch("dirs");
        let failing: Writer<'static> =
            Box::new(|_: &mut dyn Write| Err(std::io::Error::other("disk full")));
        let files = vec![(d.join("run/deep/b.csv"), failing)];
        assert_eq!(write_set(&[], files), Err(Stop::USAGE));
        assert!(listing(&d).is_empty());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn outputs_that_resolve_to_an_input_are_refused() {
        let d = scratch("inputs");
        std::fs::write(d.join("m.drive"), "design x = 1 in 0.5 .. 2\n").unwrap();
        std::fs::create_dir(d.join("sub")).unwrap();
        std::os::unix::fs::symlink(d.join("m.drive"), d.join("link.svg")).unwrap();
        std::fs::hard_link(d.join("m.drive"), d.join("hard.svg")).unwrap();
        let (input, _) = read_input(&d.join("m.drive"), "the model").unwrap();
        let mut refused = 0;
        for out in [
            d.join("m.drive"),
            d.join("sub/../m.drive"),
            d.join("./m.drive"),
            d.join("link.svg"),
            d.join("hard.svg"),
            d.join("sub"),
            d.join("m.drive/x.svg"),
        ] {
            assert_eq!(
                check_outputs(&[&input], std::slice::from_ref(&out)),
                Err(Stop::USAGE),
                "{}",
                out.display()
            );
            refused += 1;
        }
        assert_eq!(refused, 7);
        assert_eq!(check_outputs(&[&input], &[d.join("sub/new.svg")]), Ok(()));
        let twice = [d.join("a.svg"), d.join("sub/../a.svg")];
        assert_eq!(check_outputs(&[&input], &twice), Err(Stop::USAGE));
        let _ = std::fs::remove_dir_all(&d);
    }
}
