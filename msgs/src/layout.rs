//! The message layouts as data, one row per field, made by [`message!`] from the
//! struct itself: the offset from `offset_of!`, the type from the field's Rust
//! type ([`Element`]), and the meaning from the field's doc comment. The tables of
//! `docs/ipc.md` and the Python module `python/quadleg_ipc.py` are generated from
//! these rows (`cargo xtask generate`), and a test fails when a copy is stale.

use core::fmt::Write as _;

/// A field's element type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scalar {
    U32,
    U64,
    F64,
    /// A nested [`crate::PlantParams`].
    Params,
}

impl Scalar {
    pub const fn size(self) -> usize {
        match self {
            Self::U32 => 4,
            Self::U64 | Self::F64 => 8,
            Self::Params => size_of::<crate::PlantParams>(),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::U32 => "u32",
            Self::U64 => "u64",
            Self::F64 => "f64",
            Self::Params => "PlantParams",
        }
    }
}

/// What a field's Rust type is as a layout row: an element type and a count.
/// Only the types a peer in C or Python can declare implement it, so a field of
/// any other type does not compile.
pub trait Element {
    const SCALAR: Scalar;
    const COUNT: usize;

    /// The field's `f64` values; none for an integer or a nested struct.
    fn f64s_mut(&mut self) -> &mut [f64] {
        &mut []
    }

    /// Appends the field's bytes as `docs/ipc.md` lays them out: little endian.
    fn write_le(&self, out: &mut Vec<u8>);

    /// The field's value, for a reader that shows it (the bridge's status).
    fn value(&self) -> Value<'_>;
}

/// One field's value, as [`Element::value`] reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value<'a> {
    U32(u32),
    U64(u64),
    /// A scalar `f64` (one value) or a vector.
    F64(&'a [f64]),
    /// A nested message.
    Nested,
}

impl Element for u32 {
    const SCALAR: Scalar = Scalar::U32;
    const COUNT: usize = 1;

    fn value(&self) -> Value<'_> {
        Value::U32(*self)
    }

    fn write_le(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Element for u64 {
    const SCALAR: Scalar = Scalar::U64;
    const COUNT: usize = 1;

    fn value(&self) -> Value<'_> {
        Value::U64(*self)
    }

    fn write_le(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl Element for f64 {
    const SCALAR: Scalar = Scalar::F64;
    const COUNT: usize = 1;

    fn value(&self) -> Value<'_> {
        Value::F64(core::slice::from_ref(self))
    }

    fn f64s_mut(&mut self) -> &mut [f64] {
        core::slice::from_mut(self)
    }

    fn write_le(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

impl<const N: usize> Element for [f64; N] {
    const SCALAR: Scalar = Scalar::F64;
    const COUNT: usize = N;

    fn value(&self) -> Value<'_> {
        Value::F64(self)
    }

    fn f64s_mut(&mut self) -> &mut [f64] {
        self
    }

    fn write_le(&self, out: &mut Vec<u8>) {
        for x in self {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
}

/// One row: a field of a message.
#[derive(Debug)]
pub struct Field {
    pub name: &'static str,
    pub offset: usize,
    pub scalar: Scalar,
    /// 1 for a scalar, 3 for a 3-vector.
    pub count: usize,
    /// The field's doc comment.
    pub meaning: &'static str,
}

/// A message's layout.
#[derive(Debug)]
pub struct Message {
    pub name: &'static str,
    /// The iceoryx2 type name, `quadleg::<Name>.vN`.
    pub type_name: &'static str,
    pub size: usize,
    /// Who sends it to whom, for the heading; empty for a struct that only
    /// travels inside another message.
    pub direction: &'static str,
    pub fields: &'static [Field],
}

/// A message type: its layout rows.
pub trait Layout {
    const LAYOUT: Message;
}

/// A doc comment's text as a row's meaning: the lines joined, without the space
/// rustdoc keeps after `///`.
pub const fn meaning(doc: &'static str) -> &'static str {
    doc.trim_ascii()
}

/// Declares a message: the `#[repr(C)]` struct, iceoryx2's `ZeroCopySend` for
/// it behind the `zero-copy` feature, and its [`Layout`], from one definition. Every
/// field has a doc comment: it is the field's meaning in the docs' tables and
/// the Python module.
#[macro_export]
macro_rules! message {
    (
        $(#[doc = $doc:literal])*
        #[type_name($type_name:literal)]
        #[direction($direction:literal)]
        pub struct $name:ident {
            $(
                $(#[doc = $field_doc:literal])+
                pub $field:ident: $ty:ty,
            )*
        }
    ) => {
        $(#[doc = $doc])*
        #[repr(C)]
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub struct $name {
            $(
                $(#[doc = $field_doc])+
                pub $field: $ty,
            )*
        }

        // What iceoryx2's `#[derive(ZeroCopySend)]` writes, written here so that
        // the feature needs only the trait's crate (the derive's own crate pulls
        // in five more of iceoryx2's).
        // SAFETY: the struct is `#[repr(C)]` (above) and holds only fields that
        // are themselves `ZeroCopySend`, which `__is_zero_copy_send` checks at
        // compile time: plain numbers and arrays of them, no pointers, so a
        // sample means the same in every process that maps it. The type name
        // carries the layout's version.
        #[cfg(feature = "zero-copy")]
        unsafe impl iceoryx2_bb_elementary_traits::zero_copy_send::ZeroCopySend for $name {
            unsafe fn type_name() -> &'static str {
                $type_name
            }

            fn __is_zero_copy_send(&self) {
                $( iceoryx2_bb_elementary_traits::zero_copy_send::ZeroCopySend::__is_zero_copy_send(&self.$field); )*
            }
        }

        impl $crate::layout::Layout for $name {
            const LAYOUT: $crate::layout::Message = $crate::layout::Message {
                name: stringify!($name),
                type_name: $type_name,
                size: size_of::<$name>(),
                direction: $direction,
                fields: &[$(
                    $crate::layout::Field {
                        name: stringify!($field),
                        offset: core::mem::offset_of!($name, $field),
                        scalar: <$ty as $crate::layout::Element>::SCALAR,
                        count: <$ty as $crate::layout::Element>::COUNT,
                        meaning: $crate::layout::meaning(concat!($($field_doc),+)),
                    },
                )*],
            };
        }

        impl $name {
            /// Appends the message's bytes in the documented layout, little
            /// endian, field by field: the same bytes on any host.
            pub fn write_le(&self, out: &mut Vec<u8>) {
                $( $crate::layout::Element::write_le(&self.$field, out); )*
            }

            /// Calls `f` with each field's row and its value, in the layout's
            /// order.
            #[allow(unused_assignments)]
            pub fn for_each_field(
                &self,
                mut f: impl FnMut(&'static $crate::layout::Field, $crate::layout::Value<'_>),
            ) {
                let rows = <Self as $crate::layout::Layout>::LAYOUT.fields;
                let mut i = 0;
                $(
                    f(&rows[i], $crate::layout::Element::value(&self.$field));
                    i += 1;
                )*
            }

            /// Calls `f` with each field's row and its `f64` values (none for
            /// an integer), in the layout's order.
            #[allow(unused_assignments)]
            pub fn for_each_f64_mut(
                &mut self,
                mut f: impl FnMut(&'static $crate::layout::Field, &mut [f64]),
            ) {
                let rows = <Self as $crate::layout::Layout>::LAYOUT.fields;
                let mut i = 0;
                $(
                    f(&rows[i], $crate::layout::Element::f64s_mut(&mut self.$field));
                    i += 1;
                )*
            }
        }
    };
}

/// How a [`Message`]'s rows fail to tile its struct.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LayoutError {
    /// A field is not where the rows before it end.
    Misplaced {
        message: &'static str,
        field: &'static str,
        offset: usize,
        expected: usize,
    },
    /// The rows end before or after the struct does.
    Size {
        message: &'static str,
        size: usize,
        covered: usize,
    },
}

impl core::fmt::Display for LayoutError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LayoutError::Misplaced {
                message,
                field,
                offset,
                expected,
            } => write!(
                f,
                "{message}.{field} is at {offset} but the rows say {expected}"
            ),
            LayoutError::Size {
                message,
                size,
                covered,
            } => write!(f, "{message} has {size} bytes but its rows cover {covered}"),
        }
    }
}

impl std::error::Error for LayoutError {}

impl Message {
    /// Whether the rows tile the struct: contiguous, in order, to its last byte.
    pub fn check(&self) -> Result<(), LayoutError> {
        let mut at = 0;
        for f in self.fields {
            if f.offset != at {
                return Err(LayoutError::Misplaced {
                    message: self.name,
                    field: f.name,
                    offset: f.offset,
                    expected: at,
                });
            }
            at += f.scalar.size() * f.count;
        }
        if at == self.size {
            Ok(())
        } else {
            Err(LayoutError::Size {
                message: self.name,
                size: self.size,
                covered: at,
            })
        }
    }

    /// Whether the message travels only inside another one.
    pub fn is_nested(&self) -> bool {
        self.direction.is_empty()
    }

    /// The Python `struct` format, little-endian, with nested structs inlined.
    pub fn struct_format(&self) -> String {
        let mut s = String::from("<");
        self.push_format(&mut s);
        s
    }

    fn push_format(&self, s: &mut String) {
        for f in self.fields {
            let code = match f.scalar {
                Scalar::U32 => "I",
                Scalar::U64 => "Q",
                Scalar::F64 => "d",
                Scalar::Params => {
                    <crate::PlantParams as Layout>::LAYOUT.push_format(s);
                    continue;
                }
            };
            if f.count > 1 {
                let _ = write!(s, "{}", f.count);
            }
            s.push_str(code);
        }
    }
}
