//! The frames as recorded: each field of [`crate::UnitInputs`] and [`crate::UnitOutputs`]
//! is one or more typed columns ([`Recorded::COLUMNS`], from the channel table), which
//! `sdu-record` writes (through the `serde` feature: a JSON object of the columns, in
//! order) and describes (its JSON schema follows from the columns' kinds). Why columns
//! and not serde's derive: a field may be recorded as more than one column (the optional
//! accelerometer is `accel_fitted` and `accel_v`), and a real number that is not finite is
//! recorded as `null`; the columns say so once, for the schema and the serde form alike.

/// The type of one recorded column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColumnKind {
    /// A real number; one that is not finite is recorded as `null` (and reads back as NaN).
    Real,
    /// A boolean.
    Bool,
    /// An integer.
    Integer,
}

/// One recorded column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Column {
    /// Its name (the JSON key).
    pub name: &'static str,
    /// Its type.
    pub kind: ColumnKind,
    /// `None`: in every recording; `Some(n)`: recorded since schema version `n`, and absent
    /// from an older file, where it reads as its rest (inputs) or off (outputs) value.
    pub since: Option<u32>,
}

/// One column's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// [`ColumnKind::Real`].
    Real(f64),
    /// [`ColumnKind::Bool`].
    Bool(bool),
    /// [`ColumnKind::Integer`].
    Integer(i64),
}

/// A recorded value that does not fit its field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellError {
    /// The kind the field wants.
    pub wanted: ColumnKind,
}

impl core::fmt::Display for CellError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.wanted {
            ColumnKind::Integer => f.write_str("an integer out of its field's range"),
            ColumnKind::Real => f.write_str("not a real number"),
            ColumnKind::Bool => f.write_str("not a boolean"),
        }
    }
}

/// A frame whose fields are recorded as columns (implemented by the channel table).
pub trait Recorded: Sized {
    /// The frame's name.
    const NAME: &'static str;
    /// The columns, in recorded order.
    const COLUMNS: &'static [Column];
    /// Their names, in the same order.
    const NAMES: &'static [&'static str];
    /// Write the columns' values into `out` (`COLUMNS.len()` long).
    fn write_cells(&self, out: &mut [Cell]);
    /// The frame of the columns' values (`COLUMNS.len()` long); a column without a value
    /// keeps the rest (inputs) or off (outputs) value.
    fn from_cells(cells: &[Option<Cell>]) -> Result<Self, CellError>;
}

/// A field's type as columns.
pub(crate) trait Cells {
    /// Its columns' kinds.
    const KINDS: &'static [ColumnKind];
    /// Column `k`'s value.
    fn cell(&self, k: usize) -> Cell;
    /// Set from column `k`'s value (in column order).
    fn set_cell(&mut self, k: usize, c: Cell) -> Result<(), CellError>;
}

impl Cells for f64 {
    const KINDS: &'static [ColumnKind] = &[ColumnKind::Real];
    fn cell(&self, _: usize) -> Cell {
        Cell::Real(*self)
    }
    fn set_cell(&mut self, _: usize, c: Cell) -> Result<(), CellError> {
        match c {
            Cell::Real(v) => *self = v,
            _ => Err(CellError {
                wanted: ColumnKind::Real,
            })?,
        }
        Ok(())
    }
}

impl Cells for bool {
    const KINDS: &'static [ColumnKind] = &[ColumnKind::Bool];
    fn cell(&self, _: usize) -> Cell {
        Cell::Bool(*self)
    }
    fn set_cell(&mut self, _: usize, c: Cell) -> Result<(), CellError> {
        match c {
            Cell::Bool(v) => *self = v,
            _ => Err(CellError {
                wanted: ColumnKind::Bool,
            })?,
        }
        Ok(())
    }
}

/// An integer field, range-checked on reading.
macro_rules! integer_cells {
    ($($t:ty),*) => {$(
        impl Cells for $t {
            const KINDS: &'static [ColumnKind] = &[ColumnKind::Integer];
            fn cell(&self, _: usize) -> Cell {
                Cell::Integer(i64::from(*self))
            }
            fn set_cell(&mut self, _: usize, c: Cell) -> Result<(), CellError> {
                let wrong = CellError { wanted: ColumnKind::Integer };
                match c {
                    Cell::Integer(v) => *self = <$t>::try_from(v).map_err(|_| wrong)?,
                    _ => Err(wrong)?,
                }
                Ok(())
            }
        }
    )*};
}
integer_cells!(i32, u16, u32);

/// An optional reading: whether it is there, then its value (NaN when not there).
impl Cells for Option<f64> {
    const KINDS: &'static [ColumnKind] = &[ColumnKind::Bool, ColumnKind::Real];
    fn cell(&self, k: usize) -> Cell {
        if k == 0 {
            Cell::Bool(self.is_some())
        } else {
            Cell::Real(self.unwrap_or(f64::NAN))
        }
    }
    fn set_cell(&mut self, k: usize, c: Cell) -> Result<(), CellError> {
        match (k, c) {
            (0, Cell::Bool(fitted)) => *self = fitted.then_some(f64::NAN),
            (_, Cell::Real(v)) if k > 0 => {
                if let Some(x) = self {
                    *x = v;
                }
            }
            (0, _) => Err(CellError {
                wanted: ColumnKind::Bool,
            })?,
            _ => Err(CellError {
                wanted: ColumnKind::Real,
            })?,
        }
        Ok(())
    }
}

/// The most columns a frame may have (the buffers below).
pub(crate) const MAX_COLUMNS: usize = 64;

/// The columns of the fields `(names, kinds, since)`, in order; `N` is their total count.
pub(crate) const fn flatten<const N: usize>(
    fields: &[(&'static [&'static str], &'static [ColumnKind], Option<u32>)],
) -> [Column; N] {
    assert!(N <= MAX_COLUMNS, "more columns than MAX_COLUMNS");
    let mut out = [Column {
        name: "",
        kind: ColumnKind::Bool,
        since: None,
    }; N];
    let mut n = 0;
    let mut f = 0;
    while f < fields.len() {
        let (names, kinds, since) = fields[f];
        assert!(
            names.len() == kinds.len(),
            "a field's `record [...]` must name one column per kind of its type"
        );
        let mut k = 0;
        while k < kinds.len() {
            out[n] = Column {
                name: names[k],
                kind: kinds[k],
                since,
            };
            n += 1;
            k += 1;
        }
        f += 1;
    }
    assert!(n == N, "the column count");
    out
}

/// The names of `columns` (`N` of them).
pub(crate) const fn names<const N: usize>(columns: &[Column]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut k = 0;
    while k < N {
        out[k] = columns[k].name;
        k += 1;
    }
    out
}

#[cfg(feature = "serde")]
pub(crate) mod serde_form {
    //! A frame as a JSON object of its columns, in order (what `sdu-record` writes).
    use super::{Cell, ColumnKind, MAX_COLUMNS, Recorded};
    use core::marker::PhantomData;
    use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, Visitor};
    use serde::ser::{SerializeStruct, Serializer};

    struct CellOut(Cell);

    impl serde::Serialize for CellOut {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            match self.0 {
                Cell::Real(v) if v.is_finite() => s.serialize_f64(v),
                Cell::Real(_) => s.serialize_none(),
                Cell::Bool(b) => s.serialize_bool(b),
                Cell::Integer(i) => s.serialize_i64(i),
            }
        }
    }

    /// `v` as a JSON object of its columns.
    pub(crate) fn serialize<T: Recorded, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
        let n = T::COLUMNS.len();
        let mut cells = [Cell::Bool(false); MAX_COLUMNS];
        v.write_cells(&mut cells[..n]);
        let mut st = s.serialize_struct(T::NAME, n)?;
        for (c, &cell) in T::COLUMNS.iter().zip(&cells[..n]) {
            st.serialize_field(c.name, &CellOut(cell))?;
        }
        st.end()
    }

    /// A key: the index of its column.
    struct Key(&'static [&'static str]);

    impl<'de> DeserializeSeed<'de> for Key {
        type Value = usize;
        fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
            d.deserialize_identifier(self)
        }
    }

    impl Visitor<'_> for Key {
        type Value = usize;
        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("a column name")
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<usize, E> {
            self.0
                .iter()
                .position(|&n| n == v)
                .ok_or_else(|| E::unknown_field(v, self.0))
        }
    }

    struct Frame<T>(PhantomData<T>);

    impl<'de, T: Recorded> Visitor<'de> for Frame<T> {
        type Value = T;
        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            write!(f, "struct {}", T::NAME)
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
            let n = T::COLUMNS.len();
            let mut cells: [Option<Cell>; MAX_COLUMNS] = [None; MAX_COLUMNS];
            while let Some(k) = map.next_key_seed(Key(T::NAMES))? {
                if cells[k].is_some() {
                    return Err(de::Error::duplicate_field(T::NAMES[k]));
                }
                cells[k] = Some(match T::COLUMNS[k].kind {
                    ColumnKind::Real => {
                        Cell::Real(map.next_value::<Option<f64>>()?.unwrap_or(f64::NAN))
                    }
                    ColumnKind::Bool => Cell::Bool(map.next_value()?),
                    ColumnKind::Integer => Cell::Integer(map.next_value()?),
                });
            }
            for (c, cell) in T::COLUMNS.iter().zip(&cells[..n]) {
                if cell.is_none() && c.since.is_none() {
                    return Err(de::Error::missing_field(c.name));
                }
            }
            T::from_cells(&cells[..n]).map_err(de::Error::custom)
        }
    }

    /// A frame from a JSON object of its columns.
    pub(crate) fn deserialize<'de, T: Recorded, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        d.deserialize_struct(T::NAME, T::NAMES, Frame::<T>(PhantomData))
    }
}
