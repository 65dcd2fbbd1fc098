//! A model's variables as one table: name, value reference, type, causality, unit, range
//! and how each is read and written. The table drives get/set by value reference, the range
//! checks, modelDescription.xml and the documentation. A variable's value reference is its
//! position in the table; its ModelVariables index is that plus one.
//!
//! `C` is the model's settings (parameters), `I` its inputs and `S` the running simulation.
//!
//! Text settings are a second, shorter table of [`StringParam`]s: String parameters, set
//! before initialisation. Their value references follow the first table's (the k-th is
//! `variables().len() + k`), so one value reference names one variable of either table.

use crate::error::FmuError;

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

impl VarType {
    /// The XML element name.
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set before initialisation, fixed afterwards.
    Parameter,
    /// Set by the host at any communication point.
    Input,
    /// Computed by the FMU.
    Output,
    /// Computed, not for connection (states' derivatives, internal states).
    Local,
}

impl Causality {
    /// The XML attribute value.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// FMI variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Changes only before initialisation.
    Fixed,
    /// Changes continuously in time.
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI `initial`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// Computed at initialisation.
    Calculated,
}

impl Initial {
    /// The XML attribute value.
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// How a known enters an unknown's equation (FMI 2.0 `dependenciesKind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DependencyKind {
    /// No particular structure, f(v).
    Dependent,
    /// A constant factor, c·v.
    Constant,
}

impl DependencyKind {
    /// The XML attribute value.
    pub fn name(self) -> &'static str {
        match self {
            DependencyKind::Dependent => "dependent",
            DependencyKind::Constant => "constant",
        }
    }
}

/// One known (an input or a continuous state, by name) that an output or a derivative
/// depends on directly, and how.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dependency {
    /// The known's variable name.
    pub known: &'static str,
    /// How it enters.
    pub kind: DependencyKind,
}

/// `known` enters with no particular structure.
pub const fn dependent(known: &'static str) -> Dependency {
    Dependency {
        known,
        kind: DependencyKind::Dependent,
    }
}

/// `known` enters with a constant factor.
pub const fn constant(known: &'static str) -> Dependency {
    Dependency {
        known,
        kind: DependencyKind::Constant,
    }
}

/// How a variable's value is read and written (values in SI units, as f64).
pub enum Access<C, I, S> {
    /// A field of the settings `C`, settable before initialisation.
    Param {
        /// Reads the field.
        get: fn(&C) -> f64,
        /// Writes the field, after the range check.
        set: fn(&mut C, f64),
    },
    /// A field of the inputs `I`, settable at any communication point.
    Input {
        /// Reads the field.
        get: fn(&I) -> f64,
        /// Writes the field.
        set: fn(&mut I, f64),
    },
    /// Component `i` of the continuous state.
    State(usize),
    /// A value computed from the running simulation `S`.
    Computed(fn(&mut S) -> f64),
}

impl<C, I, S> Clone for Access<C, I, S> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C, I, S> Copy for Access<C, I, S> {}

/// One FMI variable.
pub struct Variable<C, I, S> {
    /// Name (flat naming convention).
    pub name: &'static str,
    /// Value reference (= position in the table).
    pub vr: u32,
    /// Base type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, where the standard allows one to be given.
    pub initial: Option<Initial>,
    /// SI unit, as declared in UnitDefinitions.
    pub unit: Option<&'static str>,
    /// Display unit (deg, deg/s).
    pub display_unit: Option<&'static str>,
    /// Smallest allowed value (inclusive), SI.
    pub min: Option<f64>,
    /// Largest allowed value (inclusive), SI.
    pub max: Option<f64>,
    /// What it is.
    pub description: &'static str,
    /// Name of the state this variable is the time derivative of.
    pub derivative_of: Option<&'static str>,
    /// For an output or a state derivative: the inputs and continuous states its value
    /// depends on directly at one instant (ModelStructure `dependencies`); `None` declares
    /// nothing (the host assumes every known).
    pub dependencies: Option<&'static [Dependency]>,
    /// Reader and writer.
    pub access: Access<C, I, S>,
}

impl<C, I, S> Clone for Variable<C, I, S> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C, I, S> Copy for Variable<C, I, S> {}

impl<C, I, S> Variable<C, I, S> {
    /// The start value of the XML: the value in the default settings `config` or the
    /// default inputs `inputs`; none for states and computed values.
    pub fn start(&self, config: &C, inputs: &I) -> Option<f64> {
        match self.access {
            Access::Param { get, .. } => Some(get(config)),
            Access::Input { get, .. } => Some(get(inputs)),
            _ => None,
        }
    }

    /// Checks a value against min/max and finiteness; returns the allowed range in words
    /// when it is refused.
    pub fn check(&self, value: f64) -> Result<(), String> {
        let range = || match (self.min, self.max) {
            (Some(a), Some(b)) => format!("finite, from {a} to {b}"),
            (Some(a), None) => format!("finite, ≥ {a}"),
            (None, Some(b)) => format!("finite, ≤ {b}"),
            (None, None) => "finite".to_string(),
        };
        if !value.is_finite() {
            return Err(range());
        }
        if self.min.is_some_and(|m| value < m) || self.max.is_some_and(|m| value > m) {
            return Err(range());
        }
        Ok(())
    }

    /// Checks a value the host or a saved state gives this variable: finite, within
    /// min/max, and a whole number for an Integer. The error names the variable.
    pub fn check_value(&self, value: f64) -> Result<(), FmuError> {
        let refuse = |allowed: String| FmuError::out_of_range(self.name, value, allowed);
        self.check(value).map_err(refuse)?;
        if self.ty == VarType::Integer && value.fract() != 0.0 {
            return Err(refuse("an integer".into()));
        }
        Ok(())
    }

    /// 1-based index in ModelVariables.
    pub fn index(&self) -> usize {
        self.vr as usize + 1
    }
}

/// A String parameter: a text field of the settings `C`, settable before initialisation
/// (causality parameter, variability fixed, initial exact; its start is the default
/// settings' value).
pub struct StringParam<C> {
    /// Name (flat naming convention).
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Reads the field.
    pub get: fn(&C) -> &str,
    /// Writes the field (any UTF-8 text; what the model cannot take it refuses at
    /// initialisation).
    pub set: fn(&mut C, String),
}

impl<C> Clone for StringParam<C> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C> Copy for StringParam<C> {}

/// One row of a variable table under construction: [`Row::param`], [`Row::input`],
/// [`Row::state`], [`Row::output`] or [`Row::local`], then the unit, range and type;
/// [`table`] numbers the rows.
pub struct Row<C, I, S>(Variable<C, I, S>);

impl<C, I, S> Row<C, I, S> {
    fn new(
        name: &'static str,
        causality: Causality,
        description: &'static str,
        access: Access<C, I, S>,
    ) -> Self {
        let (variability, initial) = match causality {
            Causality::Parameter => (Variability::Fixed, Some(Initial::Exact)),
            Causality::Input => (Variability::Continuous, None),
            _ => (Variability::Continuous, Some(Initial::Calculated)),
        };
        Row(Variable {
            name,
            vr: 0,
            ty: VarType::Real,
            causality,
            variability,
            initial,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description,
            derivative_of: None,
            dependencies: None,
            access,
        })
    }

    /// A parameter: a field of the settings.
    pub fn param(
        name: &'static str,
        description: &'static str,
        get: fn(&C) -> f64,
        set: fn(&mut C, f64),
    ) -> Self {
        Self::new(
            name,
            Causality::Parameter,
            description,
            Access::Param { get, set },
        )
    }

    /// An input: a field of the inputs.
    pub fn input(
        name: &'static str,
        description: &'static str,
        get: fn(&I) -> f64,
        set: fn(&mut I, f64),
    ) -> Self {
        Self::new(
            name,
            Causality::Input,
            description,
            Access::Input { get, set },
        )
    }

    /// Component `i` of the continuous state, as an output or a local.
    pub fn state(
        name: &'static str,
        causality: Causality,
        description: &'static str,
        i: usize,
    ) -> Self {
        Self::new(name, causality, description, Access::State(i))
    }

    /// An output computed from the simulation.
    pub fn output(name: &'static str, description: &'static str, f: fn(&mut S) -> f64) -> Self {
        Self::new(name, Causality::Output, description, Access::Computed(f))
    }

    /// A local computed from the simulation.
    pub fn local(name: &'static str, description: &'static str, f: fn(&mut S) -> f64) -> Self {
        Self::new(name, Causality::Local, description, Access::Computed(f))
    }

    /// The SI unit; `rad` and `rad/s` get the display units `deg` and `deg/s`.
    pub fn unit(mut self, u: &'static str) -> Self {
        self.0.unit = Some(u);
        if u == "rad" {
            self.0.display_unit = Some("deg");
        } else if u == "rad/s" {
            self.0.display_unit = Some("deg/s");
        }
        self
    }

    /// The smallest allowed value (inclusive), SI.
    pub fn min(mut self, m: f64) -> Self {
        self.0.min = Some(m);
        self
    }

    /// The largest allowed value (inclusive), SI.
    pub fn max(mut self, m: f64) -> Self {
        self.0.max = Some(m);
        self
    }

    /// The base type (Real unless given).
    pub fn ty(mut self, t: VarType) -> Self {
        self.0.ty = t;
        self
    }

    /// The knowns (inputs and continuous states) this output or derivative depends on
    /// directly, in any order; a known listed twice keeps its first kind. The list lives as
    /// long as the program (a table is built once).
    pub fn depends(mut self, deps: &[&[Dependency]]) -> Self {
        let mut all: Vec<Dependency> = Vec::new();
        for d in deps.iter().flat_map(|d| d.iter()) {
            if !all.iter().any(|a| a.known == d.known) {
                all.push(*d);
            }
        }
        self.0.dependencies = Some(Box::leak(all.into_boxed_slice()));
        self
    }

    /// Marks the variable as the time derivative of the state named `of`.
    pub fn der(mut self, of: &'static str) -> Self {
        self.0.derivative_of = Some(of);
        self
    }
}

/// The variables of `rows`, each with its position as value reference.
pub fn table<C, I, S>(rows: Vec<Row<C, I, S>>) -> Vec<Variable<C, I, S>> {
    rows.into_iter()
        .enumerate()
        .map(|(k, Row(v))| Variable { vr: k as u32, ..v })
        .collect()
}
