//! [`Name`]: joint, frame and link names without needing an allocator.

use crate::error::{Error, Result};
use core::fmt;

/// Longest name stored inline (bytes of UTF-8).
pub const INLINE_NAME_CAPACITY: usize = 22;

/// A name: a `&'static str` (compile-time arms), up to [`INLINE_NAME_CAPACITY`] bytes
/// stored inline (no allocator needed), or, with the `alloc` feature, any length on the heap.
///
/// Compares equal to a `&str` with the same text.
///
/// # Example
/// ```
/// use limbkin_core::Name;
/// let n = Name::new("shoulder_pan_joint").unwrap();
/// assert_eq!(n, "shoulder_pan_joint");
/// assert_eq!(n.as_str().len(), 18);
/// const BASE: Name = Name::from_static("base");
/// assert_eq!(BASE.as_str(), "base");
/// ```
#[derive(Clone)]
pub struct Name(Repr);

#[derive(Clone)]
enum Repr {
    Static(&'static str),
    Inline {
        len: u8,
        bytes: [u8; INLINE_NAME_CAPACITY],
    },
    #[cfg(feature = "alloc")]
    Heap(alloc::boxed::Box<str>),
}

impl Name {
    /// A name pointing at static text (usable in `const` and `static` items).
    pub const fn from_static(s: &'static str) -> Self {
        Self(Repr::Static(s))
    }

    /// A name holding a copy of `s`: inline when it fits, on the heap otherwise (feature
    /// `alloc`); without `alloc`, a longer name is [`Error::Capacity`].
    pub fn new(s: &str) -> Result<Self> {
        if s.len() <= INLINE_NAME_CAPACITY {
            let mut bytes = [0u8; INLINE_NAME_CAPACITY];
            bytes[..s.len()].copy_from_slice(s.as_bytes());
            return Ok(Self(Repr::Inline {
                len: s.len() as u8,
                bytes,
            }));
        }
        #[cfg(feature = "alloc")]
        {
            Ok(Self(Repr::Heap(s.into())))
        }
        #[cfg(not(feature = "alloc"))]
        {
            Err(Error::Capacity {
                what: "name length (bytes; longer names need the `alloc` feature)",
                capacity: INLINE_NAME_CAPACITY,
                needed: s.len(),
            })
        }
    }

    /// Like [`Name::new`], but a name too long for inline storage is cut at a character
    /// boundary (for error messages, where a shortened name is still useful).
    pub fn lossy(s: &str) -> Self {
        match Self::new(s) {
            Ok(n) => n,
            Err(_) => {
                let mut end = INLINE_NAME_CAPACITY;
                while !s.is_char_boundary(end) {
                    end -= 1;
                }
                Self::new(&s[..end]).unwrap_or_default()
            }
        }
    }

    /// `prefix` followed by the decimal digits of `k` (`joint3`, `link0`), inline.
    pub fn numbered(prefix: &str, k: usize) -> Result<Self> {
        let mut buf = [0u8; INLINE_NAME_CAPACITY];
        let mut digits = [0u8; 20];
        let (mut d, mut x) = (0, k);
        loop {
            digits[d] = b'0' + (x % 10) as u8;
            d += 1;
            x /= 10;
            if x == 0 {
                break;
            }
        }
        let len = prefix.len() + d;
        if len > INLINE_NAME_CAPACITY {
            return Err(Error::Capacity {
                what: "name length (bytes)",
                capacity: INLINE_NAME_CAPACITY,
                needed: len,
            });
        }
        buf[..prefix.len()].copy_from_slice(prefix.as_bytes());
        for i in 0..d {
            buf[prefix.len() + i] = digits[d - 1 - i];
        }
        Ok(Self(Repr::Inline {
            len: len as u8,
            bytes: buf,
        }))
    }

    /// The text.
    #[inline]
    pub fn as_str(&self) -> &str {
        match &self.0 {
            Repr::Static(s) => s,
            // only ever filled from a `&str` cut at a character boundary
            Repr::Inline { len, bytes } => {
                core::str::from_utf8(&bytes[..*len as usize]).unwrap_or("")
            }
            #[cfg(feature = "alloc")]
            Repr::Heap(s) => s,
        }
    }
}

impl Default for Name {
    fn default() -> Self {
        Self::from_static("")
    }
}

impl core::ops::Deref for Name {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl AsRef<str> for Name {
    fn as_ref(&self) -> &str {
        self.as_str()
    }
}

impl PartialEq for Name {
    fn eq(&self, other: &Self) -> bool {
        self.as_str() == other.as_str()
    }
}
impl Eq for Name {}

impl core::hash::Hash for Name {
    fn hash<H: core::hash::Hasher>(&self, h: &mut H) {
        self.as_str().hash(h)
    }
}

impl PartialEq<str> for Name {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for Name {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<Name> for &str {
    fn eq(&self, other: &Name) -> bool {
        *self == other.as_str()
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(feature = "alloc")]
impl From<alloc::string::String> for Name {
    fn from(s: alloc::string::String) -> Self {
        Self::new(&s).unwrap_or_default()
    }
}

#[cfg(feature = "alloc")]
impl From<&str> for Name {
    fn from(s: &str) -> Self {
        Self::new(s).unwrap_or_default()
    }
}

#[cfg(feature = "alloc")]
impl From<Name> for alloc::string::String {
    fn from(n: Name) -> Self {
        n.as_str().into()
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Name {
    fn serialize<S: serde::Serializer>(&self, s: S) -> core::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Name {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> core::result::Result<Self, D::Error> {
        let s = <alloc::string::String as serde::Deserialize>::deserialize(d)?;
        Ok(Name::from(s))
    }
}
