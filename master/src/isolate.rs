//! Isolated evaluation: closed loops run in worker processes (`master worker`), so that an FMU
//! that crashes (segfault, abort) or hangs takes down only its worker, never the master.
//!
//! - Each thread that evaluates (each rayon worker, or the main thread) owns one child process.
//!   The child loads the system once, keeps its [`Runner`] and runs closed loops on request.
//! - Protocol over the child's stdin/stdout, one frame per message: the magic `FMW1`, a u32 LE
//!   length and a JSON header ([`Request`] or [`Reply`]), a u64 LE length and a binary payload
//!   (the recorded rows as f64 LE, exact bits). Floats in headers travel as their bits. A
//!   stray byte on the child's stdout (an FMU printing) is a protocol error, not a wrong number.
//! - A run past `--run-timeout` is killed (SIGKILL) by the parent. A child that dies during a
//!   run (signal or exit) is replaced, and the run is repeated once in a fresh child in *trace*
//!   mode, which streams every recorded row and the FMUs' messages (stderr): the failure then
//!   names the signal, the communication step the crash happened in, the FMUs that are not
//!   ours and their last messages, and the rows before the crash are kept (so the run's
//!   fraction equals that of an FMU that returned fmi2Error at the same step).
//! - The results are bit-identical to in-process evaluation: the child runs the same
//!   [`Runner`] with the same overrides and early-stop rule and sends the rows back bit for bit.
//!   An FMU error crosses the boundary as its fields and is rebuilt as the same [`Error`].
//!
//! "Ours" means the modelIdentifier and GUID of one of the three FMUs this workspace packs
//! (the committed `modelDescription/*.xml`, compiled in). A system with any other FMU is
//! evaluated in workers unless `--in-process` says otherwise.
//!
//! It lives in `master`, not `cosim`: the worker applies the problem's early-stop rule
//! ([`crate::problem::StopRule`], plain data sent with each run) inside the child, where
//! stopping saves the steps.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::io::{self, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex, RwLock};
use std::time::{Duration, Instant};

use cosim::runner::{ParamHandle, ParamValue, RunResult, Runner, StepControl, System};
use cosim::system::{Origin, SystemConfig};
use fmi::fmi2::schema::{Causality, Fmi2ModelDescription};
use serde::{Deserialize, Serialize, de::DeserializeOwned};

use crate::error::{Error, Result};
use crate::problem::StopRule;

/// Where closed loops run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mode {
    /// In worker processes if the system holds an FMU that is not ours (or a run timeout is
    /// set), else in process.
    #[default]
    Auto,
    /// Always in worker processes (`--isolate`).
    Isolated,
    /// Always in this process (`--in-process`); a crashing FMU takes the master down.
    InProcess,
}

/// The process-wide isolation setting of the command line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Policy {
    /// Where runs go.
    pub mode: Mode,
    /// Wall-clock limit of one closed-loop run (isolated mode only; implies it under `Auto`).
    pub run_timeout: Option<Duration>,
    /// Forward the workers' FMU messages to stderr (`--verbose`).
    pub verbose: bool,
}

static POLICY: RwLock<Policy> = RwLock::new(Policy {
    mode: Mode::Auto,
    run_timeout: None,
    verbose: false,
});

/// Sets the policy every [`crate::experiments::Evaluator`] made afterwards follows.
pub fn set_policy(policy: Policy) {
    if let Ok(mut p) = POLICY.write() {
        *p = policy;
    }
}

/// The current policy.
pub fn policy() -> Policy {
    POLICY.read().map(|p| *p).unwrap_or_default()
}

/// The committed modelDescriptions of the FMUs this workspace packs.
const OUR_DESCRIPTIONS: [&str; 3] = [
    include_str!("../../modelDescription/it2flc_controller.xml"),
    include_str!("../../modelDescription/delta_robot.xml"),
    include_str!("../../modelDescription/delta_trajectory.xml"),
];

/// (modelIdentifier, GUID) of a Co-Simulation model description.
fn identity(md: &Fmi2ModelDescription) -> Option<(String, String)> {
    let cs = md.co_simulation.as_ref()?;
    Some((cs.model_identifier.clone(), md.guid.clone()))
}

fn our_identities() -> Vec<(String, String)> {
    OUR_DESCRIPTIONS
        .iter()
        .filter_map(|xml| xml.parse::<Fmi2ModelDescription>().ok())
        .filter_map(|md| identity(&md))
        .collect()
}

/// The modelDescription.xml of the FMU archive at `path`.
fn model_description(path: &Path) -> Result<Fmi2ModelDescription> {
    let fail = |message: String| Error::Fmu {
        path: path.to_path_buf(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut archive =
        zip::ZipArchive::new(file).map_err(|e| fail(format!("not a readable zip: {e}")))?;
    let mut entry = archive
        .by_name("modelDescription.xml")
        .map_err(|_| fail("the archive has no modelDescription.xml at its root".into()))?;
    let mut xml = String::new();
    entry
        .read_to_string(&mut xml)
        .map_err(|e| fail(format!("modelDescription.xml: {e}")))?;
    xml.parse::<Fmi2ModelDescription>()
        .map_err(|e| fail(format!("modelDescription.xml: {e}")))
}

/// The names of the FMUs of `config` that are not ours (not one of the three packed FMUs by
/// modelIdentifier and GUID).
pub fn foreign_fmus(config: &SystemConfig) -> Result<Vec<String>> {
    let ours = our_identities();
    let mut foreign = Vec::new();
    for f in &config.fmu {
        let md = model_description(&config.fmu_path(f))?;
        if !identity(&md).is_some_and(|id| ours.contains(&id)) {
            foreign.push(f.name.clone());
        }
    }
    Ok(foreign)
}

/// The isolation of `system` under the current [`policy`]: `None` to run in process.
pub fn for_system(system: &System) -> Result<Option<Isolation>> {
    let p = policy();
    let foreign = match p.mode {
        Mode::InProcess => return Ok(None),
        _ => foreign_fmus(system.config())?,
    };
    let isolate = match p.mode {
        Mode::Isolated => true,
        Mode::Auto => !foreign.is_empty() || p.run_timeout.is_some(),
        Mode::InProcess => false,
    };
    if !isolate {
        return Ok(None);
    }
    Isolation::new(system, Some(run_timeout(&p)), foreign, p.verbose).map(Some)
}

/// The wall-clock limit of one isolated run when `--run-timeout` is not given: a hanging FMU
/// fails its run after 10 minutes instead of stopping the command forever. A 4 s run of the
/// paper's loop takes about 10 ms; give `--run-timeout` for longer runs.
pub const DEFAULT_RUN_TIMEOUT: Duration = Duration::from_secs(600);

/// The run timeout of an isolated run under `policy`.
pub fn run_timeout(policy: &Policy) -> Duration {
    policy.run_timeout.unwrap_or(DEFAULT_RUN_TIMEOUT)
}

// ---- the protocol -----------------------------------------------------------------------

const MAGIC: &[u8; 4] = b"FMW1";
const MAX_HEADER: usize = 1 << 26;
const MAX_PAYLOAD: u64 = 1 << 34;

/// A message to a worker.
#[derive(Debug, Serialize, Deserialize)]
pub enum Request {
    /// Load this system (first message).
    Init {
        /// The system as TOML (overrides and algorithm applied).
        system_toml: String,
        /// Its origin label (for messages).
        origin_label: String,
        /// The directory its FMU paths are relative to.
        base_dir: PathBuf,
        /// Echo FMU messages to stderr.
        verbose: bool,
    },
    /// Run one closed loop.
    Run {
        /// Parameter overrides by `fmu.variable`.
        overrides: Vec<(String, WireValue)>,
        /// The early-stop rule (its floats as bits).
        early_stop: Option<StopRule>,
        /// Stream every row and the FMUs' messages (to locate a crash).
        trace: bool,
    },
}

/// A parameter value on the wire (Real as its bits).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum WireValue {
    /// Real (f64 bits).
    Real(u64),
    /// Integer.
    Integer(i32),
    /// Boolean.
    Boolean(bool),
}

/// A message from a worker.
#[derive(Debug, Serialize, Deserialize)]
pub enum Reply {
    /// The system is loaded and instantiated.
    Ready,
    /// Loading failed.
    InitFailed(WireError),
    /// One recorded row (payload), trace mode only.
    Row,
    /// The run ended; payload: all recorded rows.
    Done {
        /// Reached the stop time.
        complete: bool,
        /// The early stop ended it.
        stopped_by_observer: bool,
        /// The error that ended it.
        error: Option<WireError>,
        /// The FMU that asked to end the run, and the time (bits of an f64).
        #[serde(default)]
        terminated_by: Option<(String, u64)>,
    },
    /// A request the worker cannot carry out.
    Refused(String),
}

/// A [`cosim::Error`] on the wire, field by field (times as f64 bits).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum WireError {
    /// `Error::Io`.
    Io(PathBuf, String),
    /// `Error::Fmu`.
    Fmu(PathBuf, String),
    /// `Error::FmuCall`: fmu, call, status, time, messages.
    FmuCall(String, String, String, u64, Vec<String>),
    /// `Error::Config`.
    Config(String, String),
    /// `Error::Solver`: fmu, call, time, message.
    Solver(String, String, u64, String),
}

const CALLS: [&str; 22] = [
    "fmi2GetBoolean",
    "fmi2GetInteger",
    "fmi2SetString",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2SetReal",
    "fmi2GetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2DoStep",
    "fmi2Reset",
    "fmi2Terminate",
];
const STATUSES: [&str; 4] = [
    "fmi2Discard",
    "fmi2Error",
    "fmi2Fatal",
    "an unexpected status",
];

impl WireError {
    fn from_error(e: &Error) -> Self {
        match e {
            Error::Io { path, source } => WireError::Io(path.clone(), source.to_string()),
            Error::Fmu { path, message } => WireError::Fmu(path.clone(), message.clone()),
            Error::FmuCall {
                fmu,
                call,
                status,
                time,
                messages,
            } => WireError::FmuCall(
                fmu.clone(),
                call.to_string(),
                status.to_string(),
                time.to_bits(),
                messages.clone(),
            ),
            Error::Config { origin, message } => WireError::Config(origin.clone(), message.clone()),
            Error::Solver {
                fmu,
                call,
                time,
                message,
            } => WireError::Solver(
                fmu.clone(),
                call.to_string(),
                time.to_bits(),
                message.clone(),
            ),
        }
    }

    /// The same error as in the worker (same text).
    fn into_error(self) -> Error {
        match self {
            WireError::Io(path, message) => Error::Io {
                path,
                source: io::Error::other(message),
            },
            WireError::Fmu(path, message) => Error::Fmu { path, message },
            WireError::FmuCall(fmu, call, status, time, messages) => {
                let call = CALLS.iter().find(|c| **c == call);
                let status = STATUSES.iter().find(|s| **s == status);
                match (call, status) {
                    (Some(call), Some(status)) => Error::FmuCall {
                        fmu,
                        call,
                        status,
                        time: f64::from_bits(time),
                        messages,
                    },
                    _ => Error::config(
                        format!("FMU \"{fmu}\""),
                        "an FMI call failed (unknown call or status from the worker)",
                    ),
                }
            }
            WireError::Config(origin, message) => Error::Config { origin, message },
            WireError::Solver(fmu, call, time, message) => match CALLS.iter().find(|c| **c == call)
            {
                Some(call) => Error::Solver {
                    fmu,
                    call,
                    time: f64::from_bits(time),
                    message,
                },
                None => Error::config(format!("FMU \"{fmu}\""), message),
            },
        }
    }
}

fn write_frame(w: &mut impl Write, header: &impl Serialize, payload: &[u8]) -> io::Result<()> {
    let json = serde_json::to_vec(header).map_err(io::Error::other)?;
    let len = u32::try_from(json.len()).map_err(io::Error::other)?;
    w.write_all(MAGIC)?;
    w.write_all(&len.to_le_bytes())?;
    w.write_all(&json)?;
    w.write_all(&(payload.len() as u64).to_le_bytes())?;
    w.write_all(payload)?;
    w.flush()
}

/// Reads one frame; `None` at a clean end of the stream.
fn read_frame<T: DeserializeOwned>(r: &mut impl Read) -> io::Result<Option<(T, Vec<u8>)>> {
    let bad = |m: &str| io::Error::new(io::ErrorKind::InvalidData, m.to_string());
    let mut magic = [0u8; 4];
    match r.read_exact(&mut magic) {
        Ok(()) => {}
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return Ok(None),
        Err(e) => return Err(e),
    }
    if &magic != MAGIC {
        return Err(bad(
            "not a worker frame (did something, such as an FMU, print to the worker's stdout?)",
        ));
    }
    let mut len = [0u8; 4];
    r.read_exact(&mut len)?;
    let len = u32::from_le_bytes(len) as usize;
    if len > MAX_HEADER {
        return Err(bad("worker frame header too long"));
    }
    let mut json = vec![0u8; len];
    r.read_exact(&mut json)?;
    let header = serde_json::from_slice(&json).map_err(|e| bad(&e.to_string()))?;
    let mut len = [0u8; 8];
    r.read_exact(&mut len)?;
    let len = u64::from_le_bytes(len);
    if len > MAX_PAYLOAD || len % 8 != 0 {
        return Err(bad("worker frame payload of a bad length"));
    }
    let mut payload = vec![0u8; len as usize];
    r.read_exact(&mut payload)?;
    Ok(Some((header, payload)))
}

fn to_bytes(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn from_bytes(bytes: &[u8]) -> Vec<f64> {
    bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect()
}

// ---- the worker process -----------------------------------------------------------------

/// `master worker`: serves [`Request`]s on stdin with [`Reply`]s on stdout until stdin ends.
pub fn worker_main() -> Result<()> {
    // Ctrl-C reaches the whole process group: the parent decides, the worker goes on.
    let _ = ctrlc::set_handler(|| {});
    cosim::logcapture::install();
    let stdin = io::stdin();
    let mut input = BufReader::new(stdin.lock());
    let stdout = io::stdout();
    let mut output = BufWriter::new(stdout.lock());
    let pipe = |e: io::Error| Error::io("worker pipe", e);
    let Some((request, _)) = read_frame::<Request>(&mut input).map_err(pipe)? else {
        return Ok(());
    };
    let Request::Init {
        system_toml,
        origin_label,
        base_dir,
        verbose,
    } = request
    else {
        write_frame(
            &mut output,
            &Reply::Refused("expected Init first".into()),
            &[],
        )
        .map_err(pipe)?;
        return Ok(());
    };
    cosim::logcapture::set_echo(verbose);
    let loaded = SystemConfig::parse(
        &system_toml,
        Origin {
            label: origin_label,
            base_dir,
        },
    )
    .and_then(System::new)
    .map(Arc::new)
    .and_then(|system| Runner::new(Arc::clone(&system)).map(|runner| (system, runner)));
    let (system, mut runner) = match loaded {
        Ok(x) => x,
        Err(e) => {
            write_frame(
                &mut output,
                &Reply::InitFailed(WireError::from_error(&e)),
                &[],
            )
            .map_err(pipe)?;
            return Ok(());
        }
    };
    write_frame(&mut output, &Reply::Ready, &[]).map_err(pipe)?;
    let columns = system.run_columns();
    while let Some((request, _)) = read_frame::<Request>(&mut input).map_err(pipe)? {
        let Request::Run {
            overrides,
            early_stop,
            trace,
        } = request
        else {
            write_frame(&mut output, &Reply::Refused("Init twice".into()), &[]).map_err(pipe)?;
            continue;
        };
        let mut settings = Vec::with_capacity(overrides.len());
        let mut refused = None;
        for (path, value) in &overrides {
            match system.parameter(path) {
                Ok(h) => settings.push((
                    h,
                    match *value {
                        WireValue::Real(bits) => ParamValue::Real(f64::from_bits(bits)),
                        WireValue::Integer(i) => ParamValue::Integer(i),
                        WireValue::Boolean(b) => ParamValue::Boolean(b),
                    },
                )),
                Err(e) => refused = Some(e.to_string()),
            }
        }
        if let Some(rule) = &early_stop
            && let Err(why) = rule.check_columns(columns.len())
        {
            refused = Some(why);
        }
        if let Some(why) = refused {
            write_frame(&mut output, &Reply::Refused(why), &[]).map_err(pipe)?;
            continue;
        }
        if trace {
            cosim::logcapture::set_echo(true);
        }
        let mut stop = early_stop.as_ref().map(StopRule::observer);
        let mut stream_error = None;
        let run = runner.run(&settings, &mut |k, row| {
            if trace && stream_error.is_none() {
                stream_error = write_frame(&mut output, &Reply::Row, &to_bytes(row)).err();
            }
            match &mut stop {
                Some(observer) => observer(k, row),
                None => StepControl::Continue,
            }
        });
        if let Some(e) = stream_error {
            return Err(pipe(e));
        }
        if trace {
            cosim::logcapture::set_echo(verbose);
        }
        let done = Reply::Done {
            complete: run.complete,
            stopped_by_observer: run.stopped_by_observer,
            error: run.error.as_ref().map(WireError::from_error),
            terminated_by: run
                .terminated_by
                .as_ref()
                .map(|(f, t)| (f.clone(), t.to_bits())),
        };
        let payload = if trace {
            Vec::new()
        } else {
            to_bytes(&run.data)
        };
        write_frame(&mut output, &done, &payload).map_err(pipe)?;
    }
    Ok(())
}

// ---- the parent side --------------------------------------------------------------------

/// A reply and its payload.
type Frame = (Reply, Vec<u8>);

/// A lost worker: how, the rows it streamed before, its last stderr lines.
type LostRun = (Lost, Vec<f64>, Vec<String>);

/// Lines of a worker's stderr kept for a crash report.
const STDERR_TAIL: usize = 12;

/// One worker process and the threads that read its stdout and stderr.
struct Worker {
    child: Child,
    stdin: BufWriter<ChildStdin>,
    replies: Receiver<io::Result<Option<Frame>>>,
    stderr_tail: Arc<Mutex<VecDeque<String>>>,
}

impl Drop for Worker {
    fn drop(&mut self) {
        let _ = self.child.kill();
        self.reap();
    }
}

/// How waiting for a reply ended otherwise than with a reply.
enum Lost {
    /// The run timeout passed (the worker was killed).
    Timeout,
    /// The worker's stdout ended or broke: it died (status) or spoke nonsense (why).
    Died(Option<ExitStatus>, String),
}

impl Worker {
    fn spawn(exe: &Path, init: &Request, verbose: bool, timeout: Option<Duration>) -> Result<Self> {
        let mut child = Command::new(exe)
            .arg("worker")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| Error::io(exe, e))?;
        let (Some(stdin), Some(stdout), Some(stderr)) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take())
        else {
            let _ = child.kill();
            return Err(Error::config("worker process", "no pipes to the worker"));
        };
        let (tx, replies) = mpsc::channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let frame = read_frame::<Reply>(&mut r);
                let end = !matches!(frame, Ok(Some(_)));
                if tx.send(frame).is_err() || end {
                    break;
                }
            }
        });
        let stderr_tail = Arc::new(Mutex::new(VecDeque::new()));
        let tail = Arc::clone(&stderr_tail);
        std::thread::spawn(move || {
            use std::io::BufRead;
            for line in BufReader::new(stderr).lines() {
                let Ok(line) = line else { break };
                if verbose {
                    eprintln!("[worker] {line}");
                }
                if let Ok(mut t) = tail.lock() {
                    if t.len() == STDERR_TAIL {
                        t.pop_front();
                    }
                    t.push_back(line);
                }
            }
        });
        let mut w = Worker {
            child,
            stdin: BufWriter::new(stdin),
            replies,
            stderr_tail,
        };
        w.send(init)?;
        match w.receive(timeout.map(|t| Instant::now() + t)) {
            Ok((Reply::Ready, _)) => Ok(w),
            Ok((Reply::InitFailed(e), _)) => Err(e.into_error()),
            Ok((other, _)) => Err(Error::config(
                "worker process",
                format!("unexpected reply {other:?} to Init"),
            )),
            Err(lost) => Err(Error::config(
                "worker process",
                format!("while loading the system: {}", describe(&lost, timeout)),
            )),
        }
    }

    fn send(&mut self, request: &Request) -> Result<()> {
        write_frame(&mut self.stdin, request, &[])
            .map_err(|e| Error::config("worker process", format!("cannot send a request: {e}")))
    }

    /// The next reply, before `deadline` if given.
    fn receive(&mut self, deadline: Option<Instant>) -> std::result::Result<Frame, Lost> {
        let frame = match deadline {
            None => self
                .replies
                .recv()
                .map_err(|_| RecvTimeoutError::Disconnected),
            Some(d) => self
                .replies
                .recv_timeout(d.saturating_duration_since(Instant::now())),
        };
        match frame {
            Ok(Ok(Some(reply))) => Ok(reply),
            Err(RecvTimeoutError::Timeout) => {
                let _ = self.child.kill();
                self.reap();
                Err(Lost::Timeout)
            }
            Ok(Err(e)) => {
                let _ = self.child.kill();
                Err(Lost::Died(self.reap(), e.to_string()))
            }
            Ok(Ok(None)) | Err(RecvTimeoutError::Disconnected) => {
                Err(Lost::Died(self.reap(), String::new()))
            }
        }
    }

    /// Waits for the ended (or killed) worker and removes the folder it unpacked FMUs into,
    /// which a killed process cannot remove itself.
    fn reap(&mut self) -> Option<ExitStatus> {
        let status = self.child.wait().ok();
        cosim::unpack::remove_folder_of(self.child.id());
        status
    }

    fn stderr_lines(&self) -> Vec<String> {
        // The stderr reader may still be draining what the child wrote before dying.
        std::thread::sleep(Duration::from_millis(20));
        self.stderr_tail
            .lock()
            .map(|t| t.iter().cloned().collect())
            .unwrap_or_default()
    }
}

/// What happened to a lost worker, in words.
fn describe(lost: &Lost, timeout: Option<Duration>) -> String {
    match lost {
        Lost::Timeout => format!(
            "no result within the run timeout of {} s; the worker process was killed",
            timeout.map_or(0.0, |t| t.as_secs_f64())
        ),
        Lost::Died(Some(s), why) if why.is_empty() => exit_text(s),
        Lost::Died(Some(s), why) => format!("{} ({why})", exit_text(s)),
        Lost::Died(None, why) => format!("the worker process was lost ({why})"),
    }
}

/// "killed by signal 11 (SIGSEGV)" or "exited with status 3".
fn exit_text(status: &ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    if let Some(sig) = status.signal() {
        let name = match sig {
            4 => "SIGILL",
            6 => "SIGABRT",
            7 => "SIGBUS",
            8 => "SIGFPE",
            9 => "SIGKILL",
            11 => "SIGSEGV",
            13 => "SIGPIPE",
            15 => "SIGTERM",
            _ => "signal",
        };
        format!("the worker process was killed by signal {sig} ({name})")
    } else {
        format!(
            "the worker process exited with status {}",
            status.code().unwrap_or(-1)
        )
    }
}

/// The first part of a failure message that says what kind of failure it is (without time,
/// step and logged messages), for counting failures by reason.
pub fn failure_kind(message: &str) -> String {
    let first = message.lines().next().unwrap_or_default();
    let cut = [
        " at t = ",
        " in communication step",
        " during initialization",
        "; ",
    ]
    .iter()
    .filter_map(|m| first.find(m))
    .min()
    .unwrap_or(first.len());
    first[..cut].to_string()
}

static NEXT_ISOLATION: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static WORKERS: RefCell<Vec<(usize, Worker)>> = const { RefCell::new(Vec::new()) };
}

/// Stops the calling thread's worker processes (and removes what they unpacked). A thread
/// pool's thread-locals are never dropped, so a command calls this on every thread at its end.
pub fn stop_this_threads_workers() {
    let _ = WORKERS.try_with(|w| w.borrow_mut().clear());
}

/// Runs the closed loops of one system in worker processes, one per calling thread.
pub struct Isolation {
    id: usize,
    exe: PathBuf,
    init: Request,
    columns: Vec<String>,
    step: f64,
    start_time: f64,
    /// Every settable variable's handle and `fmu.variable` path.
    paths: Vec<(ParamHandle, String)>,
    foreign: Vec<String>,
    run_timeout: Option<Duration>,
    verbose: bool,
}

impl std::fmt::Debug for Isolation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Isolation")
            .field("foreign", &self.foreign)
            .field("run_timeout", &self.run_timeout)
            .finish()
    }
}

impl Isolation {
    /// Isolation of `system` (workers are started on first use); `foreign` names the FMUs that
    /// are not ours, for crash reports.
    pub fn new(
        system: &System,
        run_timeout: Option<Duration>,
        foreign: Vec<String>,
        verbose: bool,
    ) -> Result<Self> {
        let config = system.config();
        let system_toml = toml::to_string(config)
            .map_err(|e| Error::config(&config.origin.label, e.to_string()))?;
        let mut paths = Vec::new();
        for f in &config.fmu {
            let md = model_description(&config.fmu_path(f))?;
            for v in md.get_model_variables() {
                if matches!(v.causality, Causality::Parameter | Causality::Input) {
                    let path = format!("{}.{}", f.name, v.name);
                    if let Ok(h) = system.parameter(&path) {
                        paths.push((h, path));
                    }
                }
            }
        }
        let exe = std::env::current_exe().map_err(|e| Error::io("the master executable", e))?;
        let columns = system.run_columns();
        Ok(Isolation {
            id: NEXT_ISOLATION.fetch_add(1, Ordering::Relaxed),
            exe,
            init: Request::Init {
                system_toml,
                origin_label: config.origin.label.clone(),
                base_dir: config.origin.base_dir.clone(),
                verbose,
            },
            columns,
            step: config.step,
            start_time: config.start_time,
            paths,
            foreign,
            run_timeout,
            verbose,
        })
    }

    /// The FMUs that are not ours.
    pub fn foreign(&self) -> &[String] {
        &self.foreign
    }

    fn request(
        &self,
        settings: &[(ParamHandle, ParamValue)],
        early_stop: Option<&StopRule>,
        trace: bool,
    ) -> Result<Request> {
        let mut overrides = Vec::with_capacity(settings.len());
        for (h, v) in settings {
            let path = self
                .paths
                .iter()
                .find(|(p, _)| p == h)
                .map(|(_, path)| path.clone())
                .ok_or_else(|| {
                    Error::config("isolated run", "a parameter handle of another system")
                })?;
            let value = match *v {
                ParamValue::Real(x) => WireValue::Real(x.to_bits()),
                ParamValue::Integer(i) => WireValue::Integer(i),
                ParamValue::Boolean(b) => WireValue::Boolean(b),
            };
            overrides.push((path, value));
        }
        Ok(Request::Run {
            overrides,
            early_stop: early_stop.cloned(),
            trace,
        })
    }

    /// Runs this thread's worker on `f` (started, or restarted, on demand); a worker that `f`
    /// reports lost is dropped (killed).
    fn with_worker<T>(
        &self,
        f: impl FnOnce(&mut Worker) -> std::result::Result<T, (Lost, Vec<String>)>,
    ) -> Result<std::result::Result<T, (Lost, Vec<String>)>> {
        WORKERS.with(|cell| {
            let mut workers = cell.borrow_mut();
            let index = match workers.iter().position(|(k, _)| *k == self.id) {
                Some(i) => i,
                None => {
                    let w = Worker::spawn(&self.exe, &self.init, self.verbose, self.run_timeout)?;
                    workers.push((self.id, w));
                    workers.len() - 1
                }
            };
            let out = f(&mut workers[index].1);
            if out.is_err() {
                workers.swap_remove(index);
            }
            Ok(out)
        })
    }

    /// One run in a worker, or how the worker was lost (with the rows streamed before).
    fn attempt(&self, request: &Request) -> Result<std::result::Result<RunResult, LostRun>> {
        let mut rows = Vec::new();
        let out = self.with_worker(|w| {
            w.send(request)
                .map_err(|e| (Lost::Died(None, e.to_string()), Vec::new()))?;
            let deadline = self.run_timeout.map(|t| Instant::now() + t);
            loop {
                match w.receive(deadline) {
                    Ok((Reply::Row, row)) => rows.extend(from_bytes(&row)),
                    Ok((
                        Reply::Done {
                            complete,
                            stopped_by_observer,
                            error,
                            terminated_by,
                        },
                        data,
                    )) => {
                        let data = if data.is_empty() {
                            std::mem::take(&mut rows)
                        } else {
                            from_bytes(&data)
                        };
                        return Ok(Ok(RunResult {
                            columns: self.columns.clone(),
                            data,
                            complete,
                            stopped_by_observer,
                            error: error.map(WireError::into_error),
                            terminated_by: terminated_by.map(|(f, t)| (f, f64::from_bits(t))),
                        }));
                    }
                    Ok((Reply::Refused(why), _)) => {
                        return Ok(Err(Error::config("worker process", why)));
                    }
                    Ok((other, _)) => {
                        let why = format!("unexpected reply {other:?}");
                        return Err((Lost::Died(None, why), w.stderr_lines()));
                    }
                    Err(lost) => {
                        let lines = w.stderr_lines();
                        return Err((lost, lines));
                    }
                }
            }
        })?;
        Ok(match out {
            Ok(Ok(run)) => Ok(run),
            Ok(Err(e)) => return Err(e),
            Err((lost, lines)) => Err((lost, rows, lines)),
        })
    }

    /// Runs `settings` in this thread's worker with the evaluator's early-stop rule. A crash or
    /// a timeout is a failed run (its error says what happened), not an `Err`; `Err` means the
    /// worker could not be started or refused the request.
    pub fn run(
        &self,
        settings: &[(ParamHandle, ParamValue)],
        early_stop: Option<&StopRule>,
    ) -> Result<RunResult> {
        let request = self.request(settings, early_stop, false)?;
        let (lost, mut lines) = match self.attempt(&request)? {
            Ok(run) => return Ok(run),
            Err((lost, _, lines)) => (lost, lines),
        };
        let mut rows = Vec::new();
        let mut located = None;
        let mut first = self.describe(&lost);
        if let Lost::Died(..) = lost {
            // Repeat the run in a fresh worker, streaming rows, to find the step of the crash.
            let traced = self.request(settings, early_stop, true)?;
            match self.attempt(&traced)? {
                Ok(_) => first.push_str(" (a traced re-run did not crash)"),
                Err((again, r, l)) => {
                    let ncol = self.columns.len().max(1);
                    let done = r.len() / ncol;
                    rows = r;
                    rows.truncate(done * ncol);
                    lines = l;
                    first = self.describe(&again);
                    located = Some(done);
                }
            }
        }
        let mut message = first;
        match located {
            Some(0) => message.push_str(" during initialization or in communication step 0"),
            Some(k) => {
                let t = self.start_time + k as f64 * self.step;
                message.push_str(&format!(
                    " in communication step {k} (from t = {t} s; {k} rows recorded before)"
                ));
            }
            None => {}
        }
        if !self.foreign.is_empty() {
            message.push_str(&format!(
                "; FMUs not built by this project: {}",
                self.foreign.join(", ")
            ));
        }
        if !lines.is_empty() {
            message.push_str(&format!(
                "; the worker's last stderr lines:\n  {}",
                lines.join("\n  ")
            ));
        }
        Ok(RunResult {
            columns: self.columns.clone(),
            data: rows,
            complete: false,
            stopped_by_observer: false,
            error: Some(Error::config("isolated run", message)),
            terminated_by: None,
        })
    }

    fn describe(&self, lost: &Lost) -> String {
        describe(lost, self.run_timeout)
    }
}
