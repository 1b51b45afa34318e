//! The scene layer's error: what went wrong, in which file, on which line.

use std::fmt;

/// A scene could not be loaded. Displays as `file:line: message` (or `file: message`
/// where the line is not known), the way compilers report.
#[derive(Debug, thiserror::Error)]
pub struct LoadError {
    /// The file (or built-in scene name) that failed.
    pub file: String,
    /// The 1-based line where the problem is, if known.
    pub line: Option<usize>,
    /// What went wrong.
    #[source]
    pub kind: LoadErrorKind,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.file, line, self.kind),
            None => write!(f, "{}: {}", self.file, self.kind),
        }
    }
}

impl LoadError {
    /// An error in `file`, at `line` if known.
    #[must_use]
    pub fn new(file: impl Into<String>, line: Option<usize>, kind: LoadErrorKind) -> Self {
        Self {
            file: file.into(),
            line,
            kind,
        }
    }
}

/// The kinds of [`LoadError`].
#[derive(Debug, thiserror::Error)]
pub enum LoadErrorKind {
    /// The file could not be opened or read.
    #[error("cannot read file: {0}")]
    Io(#[from] std::io::Error),
    /// The file starts with a UTF-16 byte-order mark or has the NUL bytes of UTF-16 text.
    #[error("the file is UTF-16 text; OBJ files must be UTF-8 or ASCII (re-save it as UTF-8)")]
    Utf16,
    /// The file has NUL bytes: it is not a text file.
    #[error("binary data (a NUL byte): this is not an OBJ text file")]
    Binary,
    /// The text is not valid UTF-8.
    #[error("invalid UTF-8 text")]
    NotUtf8,
    /// A number could not be parsed.
    #[error("malformed number {0:?}")]
    MalformedNumber(String),
    /// A vertex statement has the wrong number of values.
    #[error("a vertex needs 3 coordinates (optionally w, or r g b); found {0} values")]
    VertexArity(usize),
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex coordinate {0} is not finite")]
    NonFinite(String),
    /// A vertex has the homogeneous coordinate w = 0.
    #[error("vertex has w = 0")]
    ZeroW,
    /// A face index is not an integer or has too many `/` parts.
    #[error("malformed face index {0:?}")]
    MalformedIndex(String),
    /// A face index points outside the file's vertex (or texture/normal) list.
    #[error("{what} index {index} is out of range: {count} defined before this line")]
    IndexOutOfRange {
        /// `vertex`, `texture coordinate` or `normal`.
        what: &'static str,
        /// The index as written.
        index: i64,
        /// How many entries it could have referred to.
        count: usize,
    },
    /// The file has no `f` statements.
    #[error("no faces: the file has no `f` statements")]
    NoFaces,
    /// Every face was degenerate and dropped.
    #[error(
        "no usable faces: all {0} faces are degenerate (fewer than 3 distinct points or zero area)"
    )]
    AllDegenerate(usize),
    /// The OBJ parser (tobj) refused the file for a reason the scan did not catch.
    #[error("OBJ parse error: {0}")]
    Parser(tobj::LoadError),
    /// A material's opacity statement (`d` or `Tr`) has no number, or one that is not
    /// finite.
    #[error("`{keyword}` needs a number from 0 to 1, found {found:?}")]
    BadOpacity {
        /// `d` or `Tr`.
        keyword: String,
        /// What stood where the number should be.
        found: String,
    },
    /// A built-in or generated scene was asked for with parameters it cannot use.
    #[error("{0}")]
    BadParameter(String),
    /// An animated scene's description file is malformed or asks for the impossible.
    #[error("animated scene description: {0}")]
    Description(String),
}
