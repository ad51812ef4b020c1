//! Reading and writing the `.npz` archive's arrays (npy inside zip), with errors that name the
//! array and the file.

use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use npyz::{DType, NpyFile, TypeChar, WriterBuilder};

use crate::error::{Result, SynergiesError};

/// An array on its way into or out of a file.
pub(super) enum Data {
    F32(Vec<f32>),
    F64(Vec<f64>),
    I64(Vec<i64>),
}

pub(super) struct Array {
    pub(super) name: &'static str,
    pub(super) shape: Vec<u64>,
    pub(super) data: Data,
}

impl Array {
    pub(super) fn descr(&self) -> &'static str {
        match self.data {
            Data::F32(_) => "<f4",
            Data::F64(_) => "<f8",
            Data::I64(_) => "<i8",
        }
    }
}

pub(super) fn write_npy<T: npyz::AutoSerialize + Copy, W: Write>(w: W, shape: &[u64], data: &[T]) -> std::io::Result<()> {
    let mut writer = npyz::WriteOptions::new().default_dtype().shape(shape).writer(w).begin_nd()?;
    writer.extend(data.iter().copied())?;
    writer.finish()
}

pub(super) struct Reader<'a, R: Read + Seek> {
    pub(super) path: &'a Path,
    pub(super) zip: &'a mut zip::ZipArchive<R>,
}

impl<R: Read + Seek> Reader<'_, R> {
    pub(super) fn array_err(&self, array: &str, message: String) -> SynergiesError {
        SynergiesError::Array { path: self.path.to_path_buf(), array: array.to_string(), message }
    }

    /// Reads one array, checking its dtype (`kind`, `size` bytes) and shape (`None` = any length).
    pub(super) fn read<T: npyz::Deserialize + Copy>(
        &mut self,
        name: &str,
        kind: TypeChar,
        size: u64,
        wanted: &str,
        shape: &[Option<usize>],
        shape_text: &str,
    ) -> Result<(Vec<usize>, Vec<T>)> {
        let path: PathBuf = self.path.to_path_buf();
        let aerr = |m: String| SynergiesError::Array { path: path.clone(), array: name.to_string(), message: m };
        let mut entry = self.zip.by_name(&format!("{name}.npy")).map_err(|e| aerr(format!("cannot open the entry: {e}")))?;
        // Read the whole entry: the zip reader checks the CRC only at the entry's end. The declared
        // size is only a hint (a corrupt or hostile archive can claim gigabytes): reserve at most
        // 64 MiB up front and let the vector grow with what the entry really holds.
        let mut bytes = Vec::with_capacity((entry.size() as usize).min(64 << 20));
        entry
            .read_to_end(&mut bytes)
            .map_err(|e| aerr(format!("cannot read the entry (truncated or corrupt archive): {e}")))?;
        let npy = NpyFile::new(&bytes[..]).map_err(|e| aerr(format!("not a valid .npy entry: {e}")))?;
        match npy.dtype() {
            DType::Plain(ts) if ts.type_char() == kind && ts.size_field() == size => {}
            other => {
                return Err(aerr(format!(
                    "dtype {}; expected {wanted} (e.g. `a.astype(np.{wanted})` before saving)",
                    match other {
                        DType::Plain(ts) => ts.to_string(),
                        d => d.descr(),
                    }
                )));
            }
        }
        let got: Vec<usize> = npy.shape().iter().map(|&d| d as usize).collect();
        let shape_ok = got.len() == shape.len() && got.iter().zip(shape).all(|(g, w)| w.is_none_or(|w| w == *g));
        if !shape_ok {
            return Err(aerr(format!("shape {}; expected {shape_text}", py_shape(&got))));
        }
        let order = npy.order();
        let mut data: Vec<T> = npy.into_vec().map_err(|e| aerr(format!("cannot read the data (truncated or corrupt?): {e}")))?;
        let len: usize = got.iter().product();
        if data.len() != len {
            return Err(aerr(format!("holds {} values for shape {}", data.len(), py_shape(&got))));
        }
        if order == npyz::Order::Fortran && got.len() > 1 {
            data = fortran_to_c(&data, &got);
        }
        Ok((got, data))
    }

    pub(super) fn f32(&mut self, name: &str, shape: &[Option<usize>], text: &str) -> Result<(Vec<usize>, Vec<f32>)> {
        self.read(name, TypeChar::Float, 4, "float32", shape, text)
    }
    pub(super) fn f64(&mut self, name: &str, shape: &[Option<usize>], text: &str) -> Result<(Vec<usize>, Vec<f64>)> {
        self.read(name, TypeChar::Float, 8, "float64", shape, text)
    }
    pub(super) fn i64(&mut self, name: &str, shape: &[Option<usize>], text: &str) -> Result<(Vec<usize>, Vec<i64>)> {
        self.read(name, TypeChar::Int, 8, "int64", shape, text)
    }
}

pub(super) fn py_shape(s: &[usize]) -> String {
    match s.len() {
        0 => "()".into(),
        1 => format!("({},)", s[0]),
        _ => format!("({})", s.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// Reorders column-major data of `shape` into row-major order.
pub(super) fn fortran_to_c<T: Copy>(data: &[T], shape: &[usize]) -> Vec<T> {
    let nd = shape.len();
    let mut out = Vec::with_capacity(data.len());
    let mut idx = vec![0usize; nd];
    for _ in 0..data.len() {
        // Fortran offset of the C-order index `idx`
        let mut off = 0;
        let mut stride = 1;
        for d in 0..nd {
            off += idx[d] * stride;
            stride *= shape[d];
        }
        out.push(data[off]);
        for d in (0..nd).rev() {
            idx[d] += 1;
            if idx[d] < shape[d] {
                break;
            }
            idx[d] = 0;
        }
    }
    out
}
