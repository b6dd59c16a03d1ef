//! Writing what satisfice produces: files go through a temporary file in the same folder and
//! a rename, so an interrupted or failed write never leaves half a file where one was, and
//! the escaping of the text formats several writers share (TOML strings, XML text).

use std::path::Path;

/// Writes `text` to `path` through `.NAME.tmp-satisfice` beside it, flushed to the disk
/// (`sync_all`) and renamed over `path`: a reader sees the old file or the whole new one,
/// never part of it, even if satisfice is killed or the machine stops half way. On failure
/// the temporary file is removed and whatever `path` held stays.
pub fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    write_through(path, text, |tmp| std::fs::File::create(tmp))
}

/// [`write_atomically`] with the temporary file opened by `open` (tests give it a writer
/// that fails half way).
fn write_through<W, F>(path: &Path, text: &str, open: F) -> std::io::Result<()>
where
    W: std::io::Write + Durable,
    F: FnOnce(&Path) -> std::io::Result<W>,
{
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.tmp-satisfice"));
    let written = open(&tmp)
        .and_then(|mut file| {
            file.write_all(text.as_bytes())?;
            file.flush()?;
            file.sync()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// A writer whose bytes can be made durable before the rename.
trait Durable {
    fn sync(&self) -> std::io::Result<()>;
}

impl Durable for std::fs::File {
    fn sync(&self) -> std::io::Result<()> {
        self.sync_all()
    }
}

/// Whether a command may write `path`: it is forced, the file does not exist, or `ours` says
/// its text is one satisfice wrote.
pub fn may_replace(path: &Path, force: bool, ours: impl Fn(&str) -> bool) -> bool {
    force || !path.exists() || std::fs::read_to_string(path).is_ok_and(|t| ours(&t))
}

/// A TOML basic string: quoted, with `"`, `\` and control characters escaped.
pub fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// XML text or attribute value with `&`, `<`, `>` and `"` escaped.
pub fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file() {
        let dir = std::env::temp_dir().join(format!("satisfice-output-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let path = dir.join("kept.txt");
        std::fs::write(&path, "old").unwrap_or_default();
        // A folder where the temporary file would go makes the write fail.
        let blocker = dir.join(".kept.txt.tmp-satisfice");
        std::fs::create_dir_all(&blocker).unwrap_or_default();
        assert!(write_atomically(&path, "new").is_err());
        assert_eq!(std::fs::read_to_string(&path).unwrap_or_default(), "old");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A temporary file that takes `limit` bytes and then fails, as a full disk would.
    struct FailsHalfWay {
        file: std::fs::File,
        limit: usize,
    }

    impl std::io::Write for FailsHalfWay {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.limit == 0 {
                return Err(std::io::Error::other("no space left on device"));
            }
            let n = buf.len().min(self.limit);
            self.limit -= n;
            self.file.write(&buf[..n])
        }

        fn flush(&mut self) -> std::io::Result<()> {
            self.file.flush()
        }
    }

    impl Durable for FailsHalfWay {
        fn sync(&self) -> std::io::Result<()> {
            self.file.sync_all()
        }
    }

    #[test]
    fn a_write_that_fails_half_way_leaves_the_old_file_and_no_temporary() {
        let dir = std::env::temp_dir().join(format!("satisfice-half-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let path = dir.join("program.json");
        std::fs::write(&path, "the previous program").unwrap_or_default();
        let text = "x".repeat(10_000);
        let result = write_through(&path, &text, |tmp| {
            Ok(FailsHalfWay {
                file: std::fs::File::create(tmp)?,
                limit: 5_000,
            })
        });
        assert!(result.is_err());
        assert_eq!(
            std::fs::read_to_string(&path).unwrap_or_default(),
            "the previous program"
        );
        assert!(!dir.join(".program.json.tmp-satisfice").exists());
        // And a whole write replaces it.
        assert!(write_atomically(&path, &text).is_ok());
        assert_eq!(std::fs::read_to_string(&path).unwrap_or_default(), text);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn strings_are_escaped() {
        assert_eq!(toml_string("a\"b\\c\n\u{1}"), "\"a\\\"b\\\\c\\n\\u0001\"");
        assert_eq!(
            xml("<a href=\"x&y\">"),
            "&lt;a href=&quot;x&amp;y&quot;&gt;"
        );
    }
}
