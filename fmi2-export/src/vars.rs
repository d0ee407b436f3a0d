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
#[macro_export]
macro_rules! variables {
    ($(#[$meta:meta])* $vis:vis enum $name:ident { $($variant:ident => $spec:expr),+ $(,)? }) => {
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
            pub fn from_vr(vr: u32) -> Option<Self> {
                Self::ALL.get(vr as usize).copied()
            }

            /// The row of the variable table of this variant.
            pub fn spec(self) -> &'static $crate::VarSpec {
                &Self::VARIABLES[self as usize]
            }
        }
    };
}
