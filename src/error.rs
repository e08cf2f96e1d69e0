//! Errors with a place and a remedy.
//!
//! Library code returns these; `main` prints them and maps them to the exit
//! statuses of docs/interface.md (2 for bad input).

use std::fmt;
use std::path::{Path, PathBuf};

/// Bad input: a script, a command-line value or a reference file that
/// cannot be used as it is. Says where (file, line, column when known),
/// what is wrong and, where one is known, what to change.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError {
    pub file: PathBuf,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub message: String,
    pub hint: Option<String>,
}

impl InputError {
    pub fn new(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        InputError {
            file: file.into(),
            line: None,
            column: None,
            message: message.into(),
            hint: None,
        }
    }

    pub fn at(mut self, line: Option<usize>, column: Option<usize>) -> Self {
        self.line = line;
        self.column = column;
        self
    }

    pub fn line(self, line: usize) -> Self {
        self.at(Some(line), None)
    }

    pub fn hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        write!(f, ": error: {}", self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, "\n  hint: {hint}")?;
        }
        Ok(())
    }
}

impl std::error::Error for InputError {}

/// Everything that can stop a job before it produces its results.
#[derive(Debug)]
pub enum Error {
    /// Bad input (exit status 2).
    Input(InputError),
    /// An output file or folder could not be written: a full disk, a
    /// folder that cannot be made, no permission (exit status 4).
    Io {
        path: PathBuf,
        source: std::io::Error,
        /// What was being done ("cannot create the folder"), or empty.
        doing: &'static str,
    },
    /// Any other failure to produce an output (a bug).
    Output(String),
}

impl Error {
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
            doing: "",
        }
    }

    /// An output folder that could not be made.
    pub fn folder(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
            doing: "cannot create the output folder: ",
        }
    }

    /// An output file that could not be written or read back (CSV, JSON).
    pub fn file(path: &Path, e: impl fmt::Display) -> Self {
        Error::Output(format!("{}: {e}", path.display()))
    }

    /// A CSV file that could not be written or read: a failure of the
    /// file itself (a full disk) stays an [`Error::Io`].
    pub fn csv(path: &Path, e: csv::Error) -> Self {
        if !e.is_io_error() {
            return Error::file(path, e);
        }
        match e.into_kind() {
            csv::ErrorKind::Io(io) => Error::io(path, io),
            other => Error::file(path, format!("{other:?}")),
        }
    }

    /// What to do about an output that could not be written.
    fn io_hint(path: &Path, e: &std::io::Error) -> String {
        use std::io::ErrorKind as K;
        match e.kind() {
            K::StorageFull | K::QuotaExceeded => {
                "the disk is full: free some space, or give --out a folder on another disk; what was written so far is kept".into()
            }
            K::NotADirectory | K::AlreadyExists => {
                let file = path
                    .ancestors()
                    .skip(1)
                    .find(|p| p.is_file())
                    .map_or("a part of the path".into(), |p| p.display().to_string());
                format!("{file} is a plain file, not a folder: give --out a folder that can be made")
            }
            K::PermissionDenied | K::ReadOnlyFilesystem => {
                "no permission to write there: give --out a folder you can write to".into()
            }
            _ => "check the folder exists and can be written to, or give --out another one".into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(e) => e.fmt(f),
            Error::Io {
                path,
                source,
                doing,
            } => write!(
                f,
                "{}: error: {doing}{source}\n  hint: {}",
                path.display(),
                Error::io_hint(path, source)
            ),
            Error::Output(msg) => write!(f, "{msg}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(e)
    }
}

/// ` (did you mean "x"?)` for the nearest of `candidates`, or nothing.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    nearest(word, candidates)
        .map(|n| format!(" (did you mean \"{n}\"?)"))
        .unwrap_or_default()
}

/// The nearest of `candidates` to `word` by edit distance, if it is close
/// enough to be a likely misspelling. A word of four or more letters is
/// also measured against the start of each candidate, so that a misspelt
/// abbreviation (`wendlnd`) finds its long name (`wendland_c2`).
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    let n = word.chars().count();
    for c in candidates {
        let mut d = edit_distance(word, c);
        if n >= 4 && c.chars().count() > n {
            // (Held to a third of the word: a short word is near the
            // start of too many names.)
            let start: String = c.chars().take(n).collect();
            let p = edit_distance(word, &start);
            if p <= n / 3 {
                d = d.min(p);
            }
        }
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .map(|(_, c)| c)
}

/// The edit distance between two words: letters added, left out or
/// changed, and two neighbours swapped, each counting 1 (the optimal
/// string alignment distance).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = (a[i - 1] != b[j - 1]) as usize;
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}
