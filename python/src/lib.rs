//! `drillstring._native`: the Rust side of the Python package. Python passes case TOML
//! text and gets back the CLI's files as text; every command runs through the library's
//! `report::outputs::Outputs::execute`, the function the CLI calls, with the GIL released.

use drillstring::case::Case;
use drillstring::map::MapError;
use drillstring::report::outputs::{Command, MapOutputs, Options, Outputs};
use drillstring::{Error, Run};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

create_exception!(
    drillstring,
    DrillstringError,
    PyException,
    "Any error of drillstring (its message is the CLI's one line)."
);
create_exception!(
    drillstring,
    CaseError,
    DrillstringError,
    "The case is invalid: its message names the file, the key and what is wrong."
);
create_exception!(
    drillstring,
    SolverError,
    DrillstringError,
    "A stage failed on a valid case (the statics did not converge, the eigensolver failed)."
);

/// The Python exception of a library error, with the message the CLI prints after
/// `error: `.
fn to_py(e: Error) -> PyErr {
    let message = e.to_string();
    exception_of(&e, message)
}

/// The class of a library error (a map's failure is of its first WOB's kind).
fn exception_of(e: &Error, message: String) -> PyErr {
    match e {
        Error::Map(MapError::NoPoint { source, .. }) => exception_of(source, message),
        Error::Case(_) | Error::Mesh(_) | Error::Input(_) | Error::Map(MapError::NoWob { .. }) => {
            CaseError::new_err(message)
        }
        Error::Static(_)
        | Error::Modal(_)
        | Error::Campbell(_)
        | Error::Map(MapError::Pool(_))
        | Error::Response(_)
        | Error::Dynamics(_)
        | Error::LoadKnot { .. }
        | Error::Fatigue(_) => SolverError::new_err(message),
        Error::Output(_) => PyOSError::new_err(message),
        Error::Stage(_) => PyRuntimeError::new_err(message),
    }
}

fn parse(text: &str, file: &str, dir: &str) -> Result<Case, Error> {
    Ok(Case::from_str_in(text, Path::new(file), Path::new(dir))?)
}

/// Validates case text as `drillstring check` does: the case, then its well and mesh
/// (`file` names it in messages, `dir` resolves a survey path); raises `CaseError` with
/// the CLI's message.
#[pyfunction]
fn validate(py: Python<'_>, text: &str, file: &str, dir: &str) -> PyResult<()> {
    py.detach(|| drillstring::Model::new(parse(text, file, dir)?).map(|_| ()))
        .map_err(to_py)
}

/// The text of a case file, read as `Case::from_file` reads it (a failure raises
/// `CaseError` with the CLI's message).
#[pyfunction]
fn read_case(path: PathBuf) -> PyResult<String> {
    std::fs::read_to_string(&path).map_err(|source| {
        to_py(Error::Case(drillstring::case::CaseError::Io {
            file: path.clone(),
            source,
        }))
    })
}

/// The TOML text as JSON (tables as objects), for `Case.to_dict`. A syntax error raises
/// `CaseError` with the CLI's message.
#[pyfunction]
fn toml_to_json(text: &str, file: &str) -> PyResult<String> {
    let value: toml::Table = toml::from_str(text).map_err(|e| {
        // The CLI's syntax message (with its line), through the case parser.
        match Case::from_str_in(text, Path::new(file), Path::new(".")) {
            Err(ce) => CaseError::new_err(ce.to_string()),
            Ok(_) => CaseError::new_err(format!("{file}: {}", e.message())),
        }
    })?;
    serde_json::to_string(&value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// JSON of a case dict as TOML text, for `Case.from_dict` (numbers keep every digit:
/// both sides write the shortest text that reads back as the same f64).
#[pyfunction]
fn json_to_toml(json: &str) -> PyResult<String> {
    let value: toml::Table = serde_json::from_str(json)
        .map_err(|e| PyValueError::new_err(format!("the case dict is not a TOML table: {e}")))?;
    toml::to_string(&value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// What a finished command keeps for `save`: the pipeline's outputs, or an operating map.
enum Finished {
    Run(Box<Outputs>),
    Map(Box<MapOutputs>),
}

/// A finished run: the CLI's files as text, and the run itself for the figures.
#[pyclass(module = "drillstring._native")]
struct NativeResult {
    finished: Mutex<Finished>,
    files: Vec<(String, String)>,
}

impl NativeResult {
    fn new(finished: Finished) -> NativeResult {
        let files = match &finished {
            Finished::Run(out) => out.files.clone(),
            Finished::Map(map) => map.files.clone(),
        };
        NativeResult {
            finished: Mutex::new(finished),
            files,
        }
    }
}

#[pymethods]
impl NativeResult {
    /// Every file of the run, in the CLI's order: `[(name, text)]`.
    fn files(&self) -> Vec<(String, String)> {
        self.files.clone()
    }

    /// Warnings of the run, in SI (as in `summary.json`); a map's failed WOB values.
    fn warnings(&self) -> PyResult<Vec<String>> {
        let finished = self
            .finished
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the run is poisoned"))?;
        Ok(match &*finished {
            Finished::Run(out) => out.run.warnings.iter().map(|w| w.si()).collect(),
            Finished::Map(map) => map.warnings(),
        })
    }

    /// Writes the files into `dir` (created if needed), and the SVG figures when `plots`;
    /// returns the paths written.
    fn save(&self, py: Python<'_>, dir: PathBuf, plots: bool) -> PyResult<Vec<PathBuf>> {
        py.detach(|| {
            let mut finished = self
                .finished
                .lock()
                .map_err(|_| Error::Output("the run is poisoned".into()))?;
            match &mut *finished {
                Finished::Run(out) => out.save(&dir, plots),
                Finished::Map(map) => map.save(&dir, plots),
            }
        })
        .map_err(to_py)
    }
}

/// The case of `text` with `--modes` applied.
fn case_with_modes(text: &str, file: &str, dir: &str, modes: Option<usize>) -> Result<Case, Error> {
    let mut case = parse(text, file, dir)?;
    if let Some(modes) = modes {
        if modes == 0 {
            return Err(Error::Input("--modes must be at least 1".into()));
        }
        case.campbell.modes = modes;
    }
    Ok(case)
}

/// Runs `command` ("static", "modal", "campbell", "td", "map") on case text, without
/// writing files; `modes` overrides `[campbell] modes` as `--modes` does, `threads` is
/// the CLI's `--threads`, `section_md`, `mode_shapes` and `speed` are used by the
/// figures of `save`.
#[pyfunction]
#[pyo3(signature = (text, file, dir, command, modes=None, threads=None, section_md=None, mode_shapes=Vec::new(), speed=0.0))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    command: &str,
    modes: Option<usize>,
    threads: Option<usize>,
    section_md: Option<f64>,
    mode_shapes: Vec<usize>,
    speed: f64,
) -> PyResult<NativeResult> {
    if command == "map" {
        let map = py
            .detach(|| {
                let case = case_with_modes(text, file, dir, modes)?;
                drillstring::report::outputs::map(case, threads, None, true, false)
            })
            .map_err(to_py)?;
        return Ok(NativeResult::new(Finished::Map(Box::new(map))));
    }
    let command = Command::from_name(command).ok_or_else(|| {
        PyValueError::new_err(format!(
            "command must be \"static\", \"modal\", \"campbell\", \"td\", \"map\" or \"report\", got {command:?}"
        ))
    })?;
    let outputs = py
        .detach(|| {
            let case = case_with_modes(text, file, dir, modes)?;
            let options = Options {
                section_md,
                threads,
                mode_shapes,
                speed,
                plots: true,
                case_units: false,
            };
            Outputs::execute(Run::new(case)?, command, options, None, &|_, _| {})
        })
        .map_err(to_py)?;
    Ok(NativeResult::new(Finished::Run(Box::new(outputs))))
}

/// `drillstring report` on case text into the folder `out` (every file, the figures when
/// `plots`, `report.html`): the CLI's own function. `command` is the line shown in the
/// report's reproduce section; the inputs hashed are the case text (named `file`) and
/// its survey file.
#[pyfunction]
#[pyo3(signature = (text, file, dir, out, command, modes=None, threads=None, section_md=None, plots=true))]
#[allow(clippy::too_many_arguments)]
fn report(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    out: PathBuf,
    command: &str,
    modes: Option<usize>,
    threads: Option<usize>,
    section_md: Option<f64>,
    plots: bool,
) -> PyResult<NativeResult> {
    use drillstring::report::html::{sha256_hex, InputFile, Reproduce};
    let outputs = py
        .detach(|| {
            let case = case_with_modes(text, file, dir, modes)?;
            let mut inputs = vec![InputFile {
                path: file.to_string(),
                sha256: sha256_hex(text.as_bytes()),
            }];
            if let Some(survey) = survey_path(text, dir) {
                inputs.push(InputFile::read(&survey).map_err(|e| Error::Output(e.to_string()))?);
            }
            let reproduce = Reproduce {
                program: format!("drillstring {}", env!("CARGO_PKG_VERSION")),
                command: command.to_string(),
                inputs,
            };
            let options = Options {
                section_md,
                threads,
                plots,
                ..Options::default()
            };
            Outputs::report(Run::new(case)?, options, out, reproduce)
        })
        .map_err(to_py)?;
    Ok(NativeResult::new(Finished::Run(Box::new(outputs))))
}

/// The survey CSV a case's text names (`well.survey`, relative to `dir`).
fn survey_path(text: &str, dir: &str) -> Option<PathBuf> {
    let table: toml::Table = toml::from_str(text).ok()?;
    let survey = table.get("well")?.get("survey")?.as_str()?;
    Some(Path::new(dir).join(survey))
}

/// The CLI's allocator setting (`src/bin/drillstring/memory.rs`): freed blocks up to
/// 32 MB stay in the heap for reuse instead of going back to the system, so the Newton
/// iterations and Krylov blocks do not pay page faults on fresh memory (about a fifth of
/// the paper case's time, docs/performance.md). It applies to the whole Python process.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn keep_freed_memory() {
    // SAFETY: mallopt only sets two of the allocator's parameters, under the allocator's
    // own lock; a rejected value leaves the default.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 64 << 20);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_freed_memory() {}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    keep_freed_memory();
    m.add("DrillstringError", m.py().get_type::<DrillstringError>())?;
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    m.add("SolverError", m.py().get_type::<SolverError>())?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    m.add_function(wrap_pyfunction!(read_case, m)?)?;
    m.add_function(wrap_pyfunction!(toml_to_json, m)?)?;
    m.add_function(wrap_pyfunction!(json_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(report, m)?)?;
    m.add_class::<NativeResult>()?;
    Ok(())
}
