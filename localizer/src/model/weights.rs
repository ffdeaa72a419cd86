//! Network weights in safetensors files: writing, and reading with every tensor's name and
//! shape checked against the network the configuration describes.

use super::ModelError;
use crate::nets::{init::sorted_tensors, LeNet, SeededVarMap};
use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;
use std::collections::HashMap;
use std::path::Path;

/// The safetensors bytes of `tensors` (names sorted: the same weights give the same bytes).
pub fn to_bytes(tensors: &[(String, Tensor)]) -> Result<Vec<u8>, candle_core::Error> {
    safetensors::tensor::serialize(tensors.iter().map(|(k, t)| (k.as_str(), t)), None)
        .map_err(|e| candle_core::Error::Msg(format!("cannot serialize weights ({e})")))
}

/// Names and shapes of the tensors of a LeNet of these dimensions.
fn expected_shapes(
    in_channels: usize,
    side: usize,
    n_classes: usize,
) -> Result<Vec<(String, Vec<usize>)>, candle_core::Error> {
    let (vars, vb) = SeededVarMap::new(0).builder(&Device::Cpu);
    LeNet::new(vb, in_channels, side, n_classes)?;
    Ok(sorted_tensors(&vars)
        .into_iter()
        .map(|(k, t)| (k, t.dims().to_vec()))
        .collect())
}

/// Reads the weights file `path` for a LeNet of `in_channels × side × side` inputs and
/// `n_classes` outputs; refuses a missing file, a damaged one, and a missing, extra or
/// misshapen tensor. Returns the network and its tensors (sorted by name).
pub fn load(
    path: &Path,
    in_channels: usize,
    side: usize,
    n_classes: usize,
) -> Result<(LeNet, Vec<(String, Tensor)>), ModelError> {
    let dev = Device::Cpu;
    if !path.exists() {
        return Err(ModelError::new(
            path,
            "",
            "missing: the model directory is incomplete (its training did not finish)",
        ));
    }
    let bytes = std::fs::read(path)
        .map_err(|e| ModelError::new(path, "", format!("cannot read ({e})")).with_source(e))?;
    let mut loaded: HashMap<String, Tensor> = candle_core::safetensors::load_buffer(&bytes, &dev)
        .map_err(|e| {
        ModelError::new(
            path,
            "",
            format!("is not a readable safetensors file ({e})"),
        )
    })?;
    let expected = expected_shapes(in_channels, side, n_classes)
        .map_err(|e| crate::model::net_failure(path, e))?;
    let mut tensors = Vec::with_capacity(expected.len());
    for (name, shape) in &expected {
        let Some(t) = loaded.remove(name) else {
            return Err(ModelError::new(
                path,
                name.as_str(),
                "tensor is missing from the weights file",
            ));
        };
        if t.dims() != shape.as_slice() {
            return Err(ModelError::new(
                path,
                name.as_str(),
                format!(
                    "tensor has shape {:?} where model.json ({in_channels} channels of \
                     {side}×{side}, N = {n_classes} cells) needs {shape:?}",
                    t.dims()
                ),
            ));
        }
        if t.dtype() != DType::F32 {
            return Err(ModelError::new(
                path,
                name.as_str(),
                format!("tensor is {:?}, not F32", t.dtype()),
            ));
        }
        tensors.push((name.clone(), t));
    }
    if let Some(extra) = loaded.keys().min() {
        return Err(ModelError::new(
            path,
            extra.as_str(),
            "tensor is not part of the network (wrong weights file?)",
        ));
    }
    let vb = VarBuilder::from_tensors(tensors.iter().cloned().collect(), DType::F32, &dev);
    let net = LeNet::new(vb, in_channels, side, n_classes)
        .map_err(|e| crate::model::net_failure(path, e))?;
    Ok((net, tensors))
}
