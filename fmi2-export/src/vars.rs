//! The variable table: one row per model variable, the single source of truth from which the
//! value-reference enum, the modelDescription.xml and the layer's access checks all follow.

/// `causality` of a ScalarVariable (FMI 2.0, section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    /// `parameter`: set by the environment, fixed or tunable.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local`.
    Local,
}

impl Causality {
    /// The attribute value in the XML.
    pub const fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// `variability` of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    /// `constant`
    Constant,
    /// `fixed`: may change only before initialization is finished.
    Fixed,
    /// `tunable`: may also change between steps (CS) or at events (ME).
    Tunable,
    /// `discrete`
    Discrete,
    /// `continuous` (Real only)
    Continuous,
}

impl Variability {
    /// The attribute value in the XML.
    pub const fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial` of a ScalarVariable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    /// `exact`
    Exact,
    /// `approx`
    Approx,
    /// `calculated`
    Calculated,
}

impl Initial {
    /// The attribute value in the XML.
    pub const fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The FMI 2.0 type of a variable, without start value (what a get/set function handles).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TypeKind {
    /// Real
    Real,
    /// Integer
    Integer,
    /// Boolean
    Boolean,
    /// String (no variable of this layer's models has it)
    String,
}

impl TypeKind {
    /// The type name in the XML and in messages.
    pub const fn name(self) -> &'static str {
        match self {
            TypeKind::Real => "Real",
            TypeKind::Integer => "Integer",
            TypeKind::Boolean => "Boolean",
            TypeKind::String => "String",
        }
    }
}

/// The FMI 2.0 scalar type of a variable, with its start value if it has one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScalarType {
    /// `Real`, start value.
    Real(Option<f64>),
    /// `Integer`, start value.
    Integer(Option<i32>),
    /// `Boolean`, start value.
    Boolean(Option<bool>),
}

impl ScalarType {
    /// The element name in the XML and in messages.
    pub const fn name(&self) -> &'static str {
        match self {
            ScalarType::Real(_) => "Real",
            ScalarType::Integer(_) => "Integer",
            ScalarType::Boolean(_) => "Boolean",
        }
    }

    /// The type without start value.
    pub const fn kind(&self) -> TypeKind {
        match self {
            ScalarType::Real(_) => TypeKind::Real,
            ScalarType::Integer(_) => TypeKind::Integer,
            ScalarType::Boolean(_) => TypeKind::Boolean,
        }
    }

    /// Whether a start value is given.
    pub const fn has_start(&self) -> bool {
        matches!(
            self,
            ScalarType::Real(Some(_)) | ScalarType::Integer(Some(_)) | ScalarType::Boolean(Some(_))
        )
    }
}

/// One row of the variable table. Build it with the `const fn` constructors, e.g.
/// `VarSpec::real("q_1", Causality::Output).unit("rad").description("joint angle 1")`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VarSpec {
    /// Value reference; set by the [`variables!`](crate::variables) macro from the row's position.
    pub vr: u32,
    /// Flat name, e.g. `q_1`.
    pub name: &'static str,
    /// Type and start value.
    pub ty: ScalarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, or `None` to leave the attribute out (the standard's default for the pair).
    pub initial: Option<Initial>,
    /// Unit name, one of [`crate::units::UNITS`].
    pub unit: Option<&'static str>,
    /// Description.
    pub description: &'static str,
    /// For a state derivative: the name of the state it is the derivative of.
    pub derivative_of: Option<&'static str>,
    /// For outputs, derivatives and initial unknowns: the names of the knowns this variable
    /// depends on directly (inputs and states; in Initialization Mode also parameters).
    /// `None` means "depends on everything" (attribute left out), `Some(&[])` means "on nothing".
    pub depends_on: Option<&'static [&'static str]>,
    /// For initial unknowns: the dependencies in Initialization Mode, if they differ from
    /// [`VarSpec::depends_on`].
    pub initial_depends_on: Option<&'static [&'static str]>,
}

impl VarSpec {
    const fn new(name: &'static str, ty: ScalarType, causality: Causality) -> Self {
        let variability = match (causality, ty) {
            (Causality::Parameter | Causality::CalculatedParameter, _) => Variability::Fixed,
            (_, ScalarType::Real(_)) => Variability::Continuous,
            _ => Variability::Discrete,
        };
        VarSpec {
            vr: 0,
            name,
            ty,
            causality,
            variability,
            initial: None,
            unit: None,
            description: "",
            derivative_of: None,
            depends_on: None,
            initial_depends_on: None,
        }
    }

    /// A Real variable (continuous, or fixed for parameters).
    pub const fn real(name: &'static str, causality: Causality) -> Self {
        Self::new(name, ScalarType::Real(None), causality)
    }

    /// An Integer variable (discrete, or fixed for parameters).
    pub const fn integer(name: &'static str, causality: Causality) -> Self {
        Self::new(name, ScalarType::Integer(None), causality)
    }

    /// A Boolean variable (discrete, or fixed for parameters).
    pub const fn boolean(name: &'static str, causality: Causality) -> Self {
        Self::new(name, ScalarType::Boolean(None), causality)
    }

    /// Sets the value reference (used by the [`variables!`](crate::variables) macro).
    pub const fn with_vr(mut self, vr: u32) -> Self {
        self.vr = vr;
        self
    }

    /// Sets a Real start value.
    pub const fn start(mut self, value: f64) -> Self {
        self.ty = ScalarType::Real(Some(value));
        self
    }

    /// Sets an Integer start value.
    pub const fn start_int(mut self, value: i32) -> Self {
        self.ty = ScalarType::Integer(Some(value));
        self
    }

    /// Sets a Boolean start value.
    pub const fn start_bool(mut self, value: bool) -> Self {
        self.ty = ScalarType::Boolean(Some(value));
        self
    }

    /// Sets the variability.
    pub const fn variability(mut self, variability: Variability) -> Self {
        self.variability = variability;
        self
    }

    /// Makes a parameter tunable.
    pub const fn tunable(self) -> Self {
        self.variability(Variability::Tunable)
    }

    /// Sets `initial`.
    pub const fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    /// Sets the unit.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    /// Sets the description.
    pub const fn description(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    /// Marks the variable as the derivative of the state `state`.
    pub const fn derivative_of(mut self, state: &'static str) -> Self {
        self.derivative_of = Some(state);
        self
    }

    /// Sets the direct dependencies (see [`VarSpec::depends_on`]).
    pub const fn depends_on(mut self, names: &'static [&'static str]) -> Self {
        self.depends_on = Some(names);
        self
    }

    /// Sets the Initialization-Mode dependencies (see [`VarSpec::initial_depends_on`]).
    pub const fn initial_depends_on(mut self, names: &'static [&'static str]) -> Self {
        self.initial_depends_on = Some(names);
        self
    }

    /// The effective `initial`: the explicit one or the standard's default for the pair
    /// (FMI 2.0, table in section 2.2.7).
    pub const fn effective_initial(&self) -> Option<Initial> {
        if let Some(i) = self.initial {
            return Some(i);
        }
        match (self.causality, self.variability) {
            (Causality::Parameter, _) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            (Causality::Input, _) => Some(Initial::Exact),
            (_, Variability::Constant) => Some(Initial::Exact),
            (Causality::Output | Causality::Local, _) => Some(Initial::Calculated),
        }
    }
}

/// A scalar value of one of the FMI types the layer handles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scalar {
    /// Real
    Real(f64),
    /// Integer
    Integer(i32),
    /// Boolean
    Boolean(bool),
}

/// A Rust type a variable can be bound to: `f64` (Real), `i32` (Integer), `bool` (Boolean).
/// The binding code of [`variables!`](crate::variables) converts through it, so the type of the
/// bound field (or hook) is the variable's type.
pub trait Value: Copy {
    /// As a scalar.
    fn to_scalar(self) -> Scalar;
    /// From a scalar of the same type, `None` for another type.
    fn from_scalar(s: Scalar) -> Option<Self>;
}

impl Value for f64 {
    fn to_scalar(self) -> Scalar {
        Scalar::Real(self)
    }
    fn from_scalar(s: Scalar) -> Option<Self> {
        match s {
            Scalar::Real(x) => Some(x),
            _ => None,
        }
    }
}

impl Value for i32 {
    fn to_scalar(self) -> Scalar {
        Scalar::Integer(self)
    }
    fn from_scalar(s: Scalar) -> Option<Self> {
        match s {
            Scalar::Integer(x) => Some(x),
            _ => None,
        }
    }
}

impl Value for bool {
    fn to_scalar(self) -> Scalar {
        Scalar::Boolean(self)
    }
    fn from_scalar(s: Scalar) -> Option<Self> {
        match s {
            Scalar::Boolean(x) => Some(x),
            _ => None,
        }
    }
}

/// The code behind the bindings of [`variables!`](crate::variables) (not called directly).
#[doc(hidden)]
pub mod bind {
    use super::{Value, VarSpec};
    use crate::model::{ModelError, ModelResult};

    fn wrong_type(spec: &VarSpec) -> ModelError {
        ModelError::error(format!(
            "variable {} is of type {}",
            spec.name,
            spec.ty.name()
        ))
    }

    /// `value` as the requested type `R`.
    #[inline]
    pub fn convert<T: Value, R: Value>(value: ModelResult<T>, spec: &VarSpec) -> ModelResult<R> {
        R::from_scalar(value?.to_scalar()).ok_or_else(|| wrong_type(spec))
    }

    /// `value` (of the requested type) as the bound type `T`.
    #[inline]
    pub fn accept<X: Value, T: Value>(value: X, spec: &VarSpec) -> ModelResult<T> {
        T::from_scalar(value.to_scalar()).ok_or_else(|| wrong_type(spec))
    }

    /// Calls a get hook.
    #[inline]
    pub fn get<M, T: Value>(model: &mut M, hook: fn(&mut M) -> ModelResult<T>) -> ModelResult<T> {
        hook(model)
    }

    /// Calls a set hook with `value` converted to its type.
    #[inline]
    pub fn set<M, X: Value, T: Value>(
        model: &mut M,
        hook: fn(&mut M, T) -> ModelResult,
        value: X,
        spec: &VarSpec,
    ) -> ModelResult {
        hook(model, accept(value, spec)?)
    }

    /// Calls a check hook (variable name, new value) before a bound field is written.
    #[inline]
    pub fn check<T: Value>(
        hook: fn(&'static str, T) -> ModelResult,
        spec: &VarSpec,
        value: T,
    ) -> ModelResult {
        hook(spec.name, value)
    }

    /// The error of a read-only variable.
    pub fn read_only(spec: &VarSpec) -> ModelResult {
        Err(ModelError::error(format!(
            "{} is computed and cannot be set",
            spec.name
        )))
    }

    /// The error of an unknown value reference.
    pub fn unknown(vr: u32) -> ModelError {
        ModelError::error(format!("unknown value reference {vr}"))
    }
}

/// One binding of [`variables!`](crate::variables): the get expression or the set statement
/// of a row (not used directly).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_binding {
    (get $m:ident; get $get:expr $(, set $set:expr)?) => {
        $crate::vars::bind::get($m, $get)
    };
    (set $m:ident, $x:ident, $spec:ident; get $get:expr) => {
        $crate::vars::bind::read_only($spec)
    };
    (set $m:ident, $x:ident, $spec:ident; get $get:expr, set $set:expr) => {
        $crate::vars::bind::set($m, $set, $x, $spec)
    };
    (get $m:ident; $($f:ident).+ $([$i:literal])? $(, $hook:ident $h:expr)?) => {
        $crate::ModelResult::Ok($m.$($f).+ $([$i])?)
    };
    (set $m:ident, $x:ident, $spec:ident; $($f:ident).+ $([$i:literal])?) => {{
        $m.$($f).+ $([$i])? = $crate::vars::bind::accept($x, $spec)?;
        $crate::ModelResult::Ok(())
    }};
    (set $m:ident, $x:ident, $spec:ident; $($f:ident).+ $([$i:literal])?, set $set:expr) => {
        $crate::vars::bind::set($m, $set, $x, $spec)
    };
    (set $m:ident, $x:ident, $spec:ident; $($f:ident).+ $([$i:literal])?, check $check:expr) => {{
        let value = $crate::vars::bind::accept($x, $spec)?;
        $crate::vars::bind::check($check, $spec, value)?;
        $m.$($f).+ $([$i])? = value;
        $crate::ModelResult::Ok(())
    }};
}

/// Declares the value-reference enum of a model and its variable table together, so that they
/// cannot drift apart. Value references are the row positions, 0, 1, 2, ...
///
/// ```
/// use fmi2_export::{variables, Causality, VarSpec};
/// variables! {
///     /// Value references of a first-order lag.
///     pub enum Vr {
///         U => VarSpec::real("u", Causality::Input).start(0.0),
///         Y => VarSpec::real("y", Causality::Output).depends_on(&[]),
///     }
/// }
/// assert_eq!(Vr::from_vr(1), Some(Vr::Y));
/// assert_eq!(Vr::VARIABLES[1].name, "y");
/// ```
///
/// With `for Model` every row also binds its variable into the model, after a second `=>`, and
/// the macro writes the get/set code (`Vr::get`, `Vr::set`; the model's `get_real` etc. call
/// them). The Rust type of the binding is the variable's type (`f64`, `i32`, `bool`). A binding
/// is one of
/// - `(field.path)` or `(field.path[i])`: read and written in place;
/// - `(field.path, check hook)`: as above, `hook(name, value) -> ModelResult` vets the value
///   before it is written;
/// - `(field.path, set hook)`: read in place, written by `hook(&mut model, value) -> ModelResult`;
/// - `(get hook)`: computed by `hook(&mut model) -> ModelResult<T>`, read-only;
/// - `(get hook, set hook)`: both through hooks.
///
/// ```
/// use fmi2_export::{variables, Causality, ModelResult, VarSpec};
/// #[derive(Default)]
/// pub struct Lag { u: [f64; 1], y: f64, n: i32 }
/// variables! {
///     /// Value references of a first-order lag.
///     pub enum Vr for Lag {
///         U => VarSpec::real("u", Causality::Input).start(0.0) => (u[0]),
///         Y => VarSpec::real("y", Causality::Output) => (get |m| Ok(2.0 * m.y)),
///         N => VarSpec::integer("n", Causality::Parameter).start_int(1)
///             => (n, check |name, n| if n > 0 { Ok(()) } else {
///                 Err(fmi2_export::ModelError::error(format!("{name} must be > 0")))
///             }),
///     }
/// }
/// let mut lag = Lag::default();
/// Vr::set_vr(&mut lag, 0, 0.5).unwrap();
/// assert_eq!(Vr::get_vr::<f64>(&mut lag, 0), Ok(0.5));
/// assert!(Vr::set_vr(&mut lag, 2, 0).is_err());
/// assert!(Vr::get_vr::<i32>(&mut lag, 0).is_err());
/// ```
#[macro_export]
macro_rules! variables {
    (@table $(#[$meta:meta])* $vis:vis enum $name:ident { $($variant:ident => $spec:expr),+ }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u32)]
        $vis enum $name { $($variant),+ }

        impl $name {
            /// Every variant, in value-reference order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];
            /// The variable table, row `vr` describing value reference `vr`.
            pub const VARIABLES: &'static [$crate::VarSpec] =
                &[$($spec.with_vr($name::$variant as u32)),+];

            /// The variant of a value reference, if there is one.
            #[inline]
            pub fn from_vr(vr: u32) -> Option<Self> {
                Self::ALL.get(vr as usize).copied()
            }

            /// The row of the variable table of this variant.
            #[inline]
            pub fn spec(self) -> &'static $crate::VarSpec {
                &Self::VARIABLES[self as usize]
            }
        }
    };
    ($(#[$meta:meta])* $vis:vis enum $name:ident { $($variant:ident => $spec:expr),+ $(,)? }) => {
        $crate::variables!(@table $(#[$meta])* $vis enum $name { $($variant => $spec),+ });
    };
    ($(#[$meta:meta])* $vis:vis enum $name:ident for $model:ty {
        $($variant:ident => $spec:expr => ($($binding:tt)+)),+ $(,)?
    }) => {
        $crate::variables!(@table $(#[$meta])* $vis enum $name { $($variant => $spec),+ });

        impl $name {
            /// Reads the variable from `model`, as the requested type `T`.
            #[inline]
            pub fn get<T: $crate::vars::Value>(self, model: &mut $model) -> $crate::ModelResult<T> {
                let spec = self.spec();
                match self {
                    $($name::$variant => $crate::vars::bind::convert(
                        $crate::__fmi2_binding!(get model; $($binding)+),
                        spec,
                    ),)+
                }
            }

            /// Writes the variable into `model`.
            #[inline]
            pub fn set<T: $crate::vars::Value>(
                self,
                model: &mut $model,
                value: T,
            ) -> $crate::ModelResult {
                let spec = self.spec();
                match self {
                    $($name::$variant => $crate::__fmi2_binding!(set model, value, spec; $($binding)+),)+
                }
            }

            /// [`Self::get`] by value reference: one `match` on `vr` itself (a single jump
            /// table, no lookup of the variant first: this runs once per value of every
            /// `fmi2Get*` call).
            #[inline]
            #[allow(non_upper_case_globals)]
            pub fn get_vr<T: $crate::vars::Value>(
                model: &mut $model,
                vr: u32,
            ) -> $crate::ModelResult<T> {
                $(const $variant: u32 = $name::$variant as u32;)+
                match vr {
                    $($variant => $crate::vars::bind::convert(
                        $crate::__fmi2_binding!(get model; $($binding)+),
                        &Self::VARIABLES[$variant as usize],
                    ),)+
                    _ => Err($crate::vars::bind::unknown(vr)),
                }
            }

            /// [`Self::set`] by value reference, as [`Self::get_vr`] one `match` on `vr`.
            #[inline]
            #[allow(non_upper_case_globals)]
            pub fn set_vr<T: $crate::vars::Value>(
                model: &mut $model,
                vr: u32,
                value: T,
            ) -> $crate::ModelResult {
                $(const $variant: u32 = $name::$variant as u32;)+
                match vr {
                    $($variant => {
                        let spec = &Self::VARIABLES[$variant as usize];
                        $crate::__fmi2_binding!(set model, value, spec; $($binding)+)
                    })+
                    _ => Err($crate::vars::bind::unknown(vr)),
                }
            }
        }
    };
}

/// Writes, inside `impl Fmi2Model for Model`, the hooks that read and write the model's
/// variables through the enum `Vr` that [`variables!`](crate::variables) declared `for Model`:
/// `get_real`, `set_real`, `get_integer` and `set_integer` by `Vr::get_vr`/`Vr::set_vr`. A model
/// that does more in one of them (the plant forgets its platform position when a Real is set)
/// names the hooks it wants and writes the rest itself:
/// `variable_hooks!(Vr: get_real, get_integer, set_integer);`.
#[macro_export]
macro_rules! variable_hooks {
    ($vr:ident) => {
        $crate::variable_hooks!($vr: get_real, set_real, get_integer, set_integer);
    };
    ($vr:ident: $($hook:ident),+ $(,)?) => {
        $($crate::variable_hooks!(@hook $vr $hook);)+
    };
    (@hook $vr:ident get_real) => {
        #[inline]
        fn get_real(&mut self, vr: u32) -> $crate::ModelResult<f64> {
            $vr::get_vr(self, vr)
        }
    };
    (@hook $vr:ident set_real) => {
        #[inline]
        fn set_real(&mut self, vr: u32, value: f64) -> $crate::ModelResult {
            $vr::set_vr(self, vr, value)
        }
    };
    (@hook $vr:ident get_integer) => {
        #[inline]
        fn get_integer(&mut self, vr: u32) -> $crate::ModelResult<i32> {
            $vr::get_vr(self, vr)
        }
    };
    (@hook $vr:ident set_integer) => {
        #[inline]
        fn set_integer(&mut self, vr: u32, value: i32) -> $crate::ModelResult {
            $vr::set_vr(self, vr, value)
        }
    };
}
