//! The loaded vehicle file a Python user holds, and its variants.

use ascent_core::batch::FieldPath;
use ascent_core::VehicleFile;
use pyo3::prelude::*;

/// A loaded vehicle file: the vehicle, the file's mission, and the name it
/// is shown by (`vehicles/x.toml`, `embedded zmap.toml`).
#[pyclass(module = "ascent._ascent", frozen)]
#[derive(Clone)]
pub struct Vehicle {
    pub(crate) file: VehicleFile,
    pub(crate) source: String,
}

#[pymethods]
impl Vehicle {
    /// The vehicle's name (`name` in the file).
    #[getter]
    fn name(&self) -> &str {
        &self.file.vehicle.name
    }

    /// Where the vehicle came from, as messages name it.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The body's name (a preset or the file's own `[body]`).
    #[getter]
    fn body(&self) -> &str {
        &self.file.body_name
    }

    /// The vehicle's lift-off mass, kg.
    #[getter]
    fn lift_off_mass_kg(&self) -> f64 {
        self.file.vehicle.lift_off_mass()
    }

    /// The value of a field, by the key path a sweep or dispersion names
    /// (`mission.guidance.tau_s`, `stage[0].propellant_kg`), in its key's unit.
    fn get(&self, field: &str) -> PyResult<f64> {
        let (v, m) = (&self.file.vehicle, &self.file.mission);
        let path = FieldPath::resolve(field, v, m).map_err(crate::refused)?;
        Ok(path.get(v, m))
    }

    /// A copy with the fields of `values` (a dict, or pairs, of key path →
    /// value in its key's unit) set as a sweep sets them. Checked when
    /// flown, as a sweep's are.
    fn with_values(&self, values: &Bound<'_, PyAny>) -> PyResult<Vehicle> {
        let values: Vec<(String, f64)> = if values.hasattr("items")? {
            values.call_method0("items")?.try_iter()?.map(|pair| pair?.extract()).collect::<PyResult<_>>()?
        } else {
            values.extract()?
        };
        let mut out = self.clone();
        for (field, value) in values {
            let path = FieldPath::resolve(&field, &out.file.vehicle, &out.file.mission).map_err(crate::refused)?;
            path.set(&mut out.file.vehicle, &mut out.file.mission, &self.file.mission, value);
        }
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!("<ascent.Vehicle {:?} from {:?}>", self.file.vehicle.name, self.source)
    }
}

/// Load a vehicle file from its text; `source` names it in messages.
#[pyfunction]
#[pyo3(signature = (text, source))]
pub fn loads(py: Python<'_>, text: &str, source: &str) -> PyResult<Vehicle> {
    match ascent_core::load_str(text) {
        Ok(file) => Ok(Vehicle { file, source: source.to_string() }),
        Err(e) => Err(crate::load_error(py, source, &e)),
    }
}
