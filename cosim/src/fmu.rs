//! FMU import with rust-fmi: unpack and check an archive, resolve variable names to value
//! references once, and drive Co-Simulation instances with errors that name the FMU, the call
//! and what the FMU logged.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};

use crate::me::{MeSlave, Settings};
use crate::system::{DEFAULT_RTOL, FmuConfig, Interface, Solver};
use fmi::fmi2::schema::{Causality, ScalarVariableElement, Variability};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::FmiImport;

use crate::error::{Error, Result};
use crate::logcapture;

/// Whether the zip archive at `path` lacks the entry `name` (`None`: not a readable zip).
fn archive_lacks(path: &Path, name: &str) -> Option<bool> {
    let file = std::fs::File::open(path).ok()?;
    let archive = zip::ZipArchive::new(file).ok()?;
    Some(archive.index_for_name(name).is_none())
}

/// The FMI type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    /// Real
    Real,
    /// Integer
    Integer,
    /// Boolean
    Boolean,
    /// String (set as a parameter, not exchanged)
    String,
    /// Enumeration (not exchanged by this master)
    Other,
}

/// What the master needs to know of one variable.
#[derive(Clone, Debug, PartialEq)]
pub struct VarInfo {
    /// Value reference.
    pub vr: u32,
    /// Type.
    pub ty: VarType,
    /// Causality as in the XML (`input`, `output`, `parameter`, ...).
    pub causality: &'static str,
    /// Whether the variable may be set after initialization (inputs, tunable parameters).
    pub tunable: bool,
}

/// A loaded, checked FMU archive (shared by all instances; `Sync`).
pub struct FmuArchive {
    /// The name the system gives this FMU.
    pub name: String,
    /// The archive.
    pub path: PathBuf,
    import: Fmi2Import,
    vars: HashMap<String, VarInfo>,
    co_simulation: bool,
    model_exchange: bool,
    /// Model Exchange: continuous states, event indicators, whether
    /// `fmi2CompletedIntegratorStep` is needed.
    me_sizes: (usize, usize, bool),
}

/// How one FMU of a system is run: its interface and, for Model Exchange, the solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integration {
    /// Co-Simulation.
    CoSimulation,
    /// Model Exchange with this solver.
    ModelExchange(Settings),
}

impl std::fmt::Debug for FmuArchive {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FmuArchive")
            .field("name", &self.name)
            .field("path", &self.path)
            .finish()
    }
}

impl FmuArchive {
    /// Loads `path` as the FMU called `name`: the archive must exist, be a zip with a
    /// modelDescription.xml of FMI 2.0 that offers Co-Simulation or Model Exchange.
    pub fn load(name: &str, path: &Path) -> Result<Self> {
        let fail = |message: String| Error::Fmu {
            path: path.to_path_buf(),
            message,
        };
        if path.is_dir() {
            return Err(fail("is a folder, not an FMU file".into()));
        }
        if !path.is_file() {
            return Err(fail("no such FMU file".into()));
        }
        crate::output::protect_input(path);
        // Too large is refused before anything is read; an archive that cannot be read at all
        // is named by the checks below.
        if crate::unpack::archive_is_readable(path) {
            crate::unpack::check_unpacked_size(path, crate::unpack::MAX_UNPACKED_BYTES)
                .map_err(|e| fail(format!("refused: {e}")))?;
        }
        let peek = fmi::import::peek_descr_path(path).map_err(|e| {
            fail(match archive_lacks(path, "modelDescription.xml") {
                Some(true) => "the archive has no modelDescription.xml at its root".to_string(),
                _ => format!("not a readable FMU archive: {e}"),
            })
        })?;
        if !peek.fmi_version.starts_with("2.") {
            return Err(fail(format!(
                "fmiVersion is \"{}\"; this master runs FMI 2.0 FMUs only",
                peek.fmi_version
            )));
        }
        let import: Fmi2Import = crate::unpack::unpack(path)
            .map_err(|e| fail(format!("cannot unpack or read the FMU: {e}")))?;
        let md = import.model_description();
        if md.co_simulation.is_none() && md.model_exchange.is_none() {
            return Err(fail(
                "the FMU offers neither Co-Simulation nor Model Exchange".into(),
            ));
        }
        let me_sizes = (
            md.num_states(),
            md.num_event_indicators(),
            md.model_exchange
                .as_ref()
                .is_some_and(|me| me.completed_integrator_step_not_needed != Some(true)),
        );
        let mut vars = HashMap::new();
        for v in md.get_model_variables() {
            let ty = match v.elem {
                ScalarVariableElement::Real(_) => VarType::Real,
                ScalarVariableElement::Integer(_) => VarType::Integer,
                ScalarVariableElement::Boolean(_) => VarType::Boolean,
                ScalarVariableElement::String => VarType::String,
                _ => VarType::Other,
            };
            let causality = match v.causality {
                Causality::Parameter => "parameter",
                Causality::CalculatedParameter => "calculatedParameter",
                Causality::Input => "input",
                Causality::Output => "output",
                Causality::Local => "local",
                Causality::Independent => "independent",
            };
            let tunable = matches!(v.causality, Causality::Input)
                || (matches!(v.causality, Causality::Parameter)
                    && matches!(v.variability, Some(Variability::Tunable)));
            vars.insert(
                v.name.clone(),
                VarInfo {
                    vr: v.value_reference,
                    ty,
                    causality,
                    tunable,
                },
            );
        }
        Ok(FmuArchive {
            name: name.to_string(),
            path: path.to_path_buf(),
            co_simulation: md.co_simulation.is_some(),
            model_exchange: md.model_exchange.is_some(),
            import,
            vars,
            me_sizes,
        })
    }

    /// The variable called `var`, or an error that names the FMU file and the variable.
    pub fn var(&self, var: &str) -> Result<&VarInfo> {
        self.vars.get(var).ok_or_else(|| Error::Fmu {
            path: self.path.clone(),
            message: format!("FMU \"{}\" has no variable named \"{var}\"", self.name),
        })
    }

    /// Whether the FMU offers `interface`.
    pub fn offers(&self, interface: Interface) -> bool {
        match interface {
            Interface::CoSimulation => self.co_simulation,
            Interface::ModelExchange => self.model_exchange,
        }
    }

    /// How the system's `[[fmu]]` table `f` runs this FMU: its `interface` (default
    /// Co-Simulation when offered, else Model Exchange), which the FMU must offer, and the
    /// solver with its defaults (docs/model-exchange.md 4).
    pub fn integration(&self, f: &FmuConfig) -> Result<Integration> {
        let interface = f.interface.unwrap_or(if self.co_simulation {
            Interface::CoSimulation
        } else {
            Interface::ModelExchange
        });
        if !self.offers(interface) {
            let other = match interface {
                Interface::CoSimulation => "model-exchange",
                Interface::ModelExchange => "co-simulation",
            };
            return Err(Error::Fmu {
                path: self.path.clone(),
                message: format!(
                    "FMU \"{}\": interface = \"{}\" was asked for, but the FMU does not offer \
                     it (its modelDescription.xml has no <{}> element); it offers \"{other}\"",
                    self.name,
                    interface.as_str(),
                    match interface {
                        Interface::CoSimulation => "CoSimulation",
                        Interface::ModelExchange => "ModelExchange",
                    }
                ),
            });
        }
        f.check_integration().map_err(|message| Error::Fmu {
            path: self.path.clone(),
            message,
        })?;
        Ok(match interface {
            Interface::CoSimulation => Integration::CoSimulation,
            Interface::ModelExchange => {
                let rtol = f.rtol.unwrap_or(DEFAULT_RTOL);
                Integration::ModelExchange(Settings {
                    solver: f.solver.unwrap_or(Solver::Tsit45),
                    rtol,
                    atol: f.atol.unwrap_or(rtol),
                    h_max: f.h_max,
                })
            }
        })
    }

    /// A new Co-Simulation instance (one per worker thread; `reset` it between runs).
    pub fn instantiate(&self) -> Result<Slave> {
        self.instantiate_as(Integration::CoSimulation)
    }

    /// A new instance run as `how` says (one per worker thread; `reset` it between runs).
    pub fn instantiate_as(&self, how: Integration) -> Result<Slave> {
        logcapture::install();
        let instance_name = logcapture::unique_instance_name(&self.name);
        let failed = |e: fmi::Error| {
            let messages = logcapture::take(&instance_name);
            Error::Fmu {
                path: self.path.clone(),
                message: format!("fmi2Instantiate failed: {e}; the FMU logged: {messages:?}"),
            }
        };
        let inner = match how {
            Integration::CoSimulation => {
                if !self.co_simulation {
                    return Err(Error::Fmu {
                        path: self.path.clone(),
                        message: format!("FMU \"{}\" does not offer Co-Simulation", self.name),
                    });
                }
                Inner::Cs(Box::new(
                    self.import
                        .instantiate_cs(&instance_name, false, false)
                        .map_err(failed)?,
                ))
            }
            Integration::ModelExchange(settings) => {
                let instance = self
                    .import
                    .instantiate_me(&instance_name, false, false)
                    .map_err(failed)?;
                Inner::Me(Box::new(MeSlave::new(
                    instance,
                    self.name.clone(),
                    instance_name.clone(),
                    self.me_sizes,
                    settings,
                )))
            }
        };
        Ok(Slave {
            fmu: self.name.clone(),
            instance_name,
            inner,
            time: 0.0,
        })
    }
}

/// One Co-Simulation instance. Not `Send` (rust-fmi's instance holds a raw pointer): create one
/// per thread.
pub struct Slave {
    fmu: String,
    instance_name: String,
    inner: Inner,
    time: f64,
}

/// The instance behind a [`Slave`].
enum Inner {
    Cs(Box<InstanceCS>),
    Me(Box<MeSlave>),
}

/// Runs `$body` with `$i` bound to the instance's common FMI API, whatever its interface.
macro_rules! common {
    ($self:ident, $i:ident => $body:expr) => {
        match &mut $self.inner {
            Inner::Cs($i) => $body,
            Inner::Me(m) => {
                let $i = &mut m.fmu.instance;
                $body
            }
        }
    };
}

impl Drop for Slave {
    fn drop(&mut self) {
        logcapture::forget(&self.instance_name);
    }
}

impl Slave {
    /// `Ok` for a call that succeeded, else its error (what the instance logged with it). The
    /// success path is a comparison, inlined into every call; the error is built out of line.
    #[inline]
    fn check(&self, call: &'static str, r: std::result::Result<Fmi2Res, Fmi2Error>) -> Result<()> {
        match r {
            Ok(_) => Ok(()),
            Err(e) => Err(self.call_failed(call, &e)),
        }
    }

    #[cold]
    #[inline(never)]
    fn call_failed(&self, call: &'static str, e: &Fmi2Error) -> crate::error::Error {
        crate::error::call_error(&self.fmu, &self.instance_name, call, e, self.time)
    }

    /// Model Exchange: the events handled since initialization (None for Co-Simulation).
    pub fn events(&self) -> Option<u64> {
        match &self.inner {
            Inner::Cs(_) => None,
            Inner::Me(m) => Some(m.events),
        }
    }

    /// fmi2SetupExperiment without tolerance, with the run's stop time if it has one.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<()> {
        self.time = start_time;
        let r = common!(self, i => i.setup_experiment(None, start_time, stop_time));
        self.check("fmi2SetupExperiment", r)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let r = common!(self, i => i.enter_initialization_mode());
        self.check("fmi2EnterInitializationMode", r)
    }

    /// fmi2ExitInitializationMode; for Model Exchange then the initial event iteration and
    /// Continuous-Time Mode. `Ok(true)`: the FMU asks to terminate at once.
    pub fn exit_initialization_mode(&mut self) -> Result<bool> {
        let r = common!(self, i => i.exit_initialization_mode());
        self.check("fmi2ExitInitializationMode", r)?;
        match &mut self.inner {
            Inner::Cs(_) => Ok(false),
            Inner::Me(m) => m.initialized(self.time),
        }
    }

    /// fmi2SetReal.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let r = common!(self, i => i.set_real(vrs, values));
        self.check("fmi2SetReal", r)
    }

    /// fmi2GetReal.
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        let r = common!(self, i => i.get_real(vrs, values));
        self.check("fmi2GetReal", r)
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        let r = common!(self, i => i.set_integer(vrs, values));
        self.check("fmi2SetInteger", r)
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        let r = common!(self, i => i.get_integer(vrs, values));
        self.check("fmi2GetInteger", r)
    }

    /// fmi2GetBoolean (as fmi2Boolean integers: 0 is false).
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        let r = common!(self, i => i.get_boolean(vrs, values));
        self.check("fmi2GetBoolean", r)
    }

    /// fmi2SetString.
    pub fn set_string(&mut self, vrs: &[u32], values: &[std::ffi::CString]) -> Result<()> {
        let r = common!(self, i => i.set_string(vrs, values).map(|()| Fmi2Res::OK));
        self.check("fmi2SetString", r)
    }

    /// fmi2SetBoolean (fmi2Boolean values: 0 is false).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        let r = common!(self, i => i.set_boolean(vrs, values));
        self.check("fmi2SetBoolean", r)
    }

    /// fmi2DoStep from `t` by `h`: `Ok(false)` when done, `Ok(true)` when the FMU discarded
    /// the step and asks to end the simulation (fmi2Discard with fmi2Terminated true, FMI 2.0
    /// section 4.2.3), an error otherwise.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<bool> {
        self.do_step_until(t, h, t + h)
    }

    /// [`Slave::do_step`] where the next communication point is `t_next` (the runner's
    /// `t0 + (k + 1) h`, which may differ from `t + h` in the last bit): a Model Exchange FMU
    /// is integrated to exactly `t_next`, so that a time event on the grid shows in its row.
    #[inline]
    pub fn do_step_until(&mut self, t: f64, h: f64, t_next: f64) -> Result<bool> {
        self.time = t;
        let instance = match &mut self.inner {
            Inner::Cs(i) => i,
            Inner::Me(m) => {
                let ended = m.do_step(t, h, t_next)?;
                if !ended {
                    self.time = t_next;
                }
                return Ok(ended);
            }
        };
        let r = instance.do_step(t, h, true);
        if matches!(r, Err(Fmi2Error::Discard)) && matches!(instance.terminated(), Ok(true)) {
            logcapture::take(&self.instance_name);
            return Ok(true);
        }
        self.check("fmi2DoStep", r)?;
        self.time = t + h;
        Ok(false)
    }

    /// fmi2Reset.
    pub fn reset(&mut self) -> Result<()> {
        let r = common!(self, i => i.reset());
        if let Inner::Me(m) = &mut self.inner {
            m.clear();
        }
        self.time = 0.0;
        logcapture::take(&self.instance_name);
        self.check("fmi2Reset", r)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<()> {
        let r = common!(self, i => i.terminate());
        self.check("fmi2Terminate", r)
    }
}
