//! A second, tiny model on the framework (x' = −k x + u, exact steps): the framework serves
//! any model crate, not only BatWing. It runs through the generic C-function bodies and
//! through `export_fmi2!`, saves and restores its state, and gets its own description.

use std::ffi::CString;
use std::ptr;
use std::sync::LazyLock;

use batwing_fmi::fmi2::ffi::*;
use batwing_fmi::fmi2::{co_simulation, common, fmu_states, model_exchange, values, xml};
use batwing_fmi::variable::{table, Causality, Row, StringParam};
use batwing_fmi::{Documentation, FmuError, Kind, Model, ModelInfo, Var};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Config {
    k: f64,
    x0: f64,
    label: String,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            k: 2.0,
            x0: 1.0,
            label: "toy".into(),
        }
    }
}

fn label(c: &Config) -> &str {
    &c.label
}

fn set_label(c: &mut Config, v: String) {
    c.label = v;
}

static STRINGS: [StringParam<Config>; 1] = [StringParam {
    name: "label",
    description: "A label",
    get: label,
    set: set_label,
}];

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Inputs {
    u: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Saved {
    time: f64,
    x: f64,
    u: f64,
}

#[derive(Debug, Clone)]
struct Toy {
    k: f64,
    time: f64,
    x: f64,
    inputs: Inputs,
    /// How often fmi2Terminate reached the model.
    terminated: u32,
}

static VARIABLES: LazyLock<Vec<Var<Toy>>> = LazyLock::new(|| {
    table(vec![
        Row::input("u", "Forcing", |i: &Inputs| i.u, |i, v| i.u = v)
            .min(-10.0)
            .max(10.0),
        Row::state("x", Causality::Output, "State", 0),
        Row::local("der_x", "x'", |s: &mut Toy| -s.k * s.x + s.inputs.u).der("x"),
        Row::param("k", "Rate", |c: &Config| c.k, |c, v| c.k = v)
            .unit("Hz")
            .min(0.0),
        Row::param("x0", "Initial x", |c: &Config| c.x0, |c, v| c.x0 = v),
        Row::local("terminated", "Terminations seen", |s: &mut Toy| {
            f64::from(s.terminated)
        }),
    ])
});

impl Model for Toy {
    type Config = Config;
    type Inputs = Inputs;
    type Saved = Saved;

    const INFO: ModelInfo = ModelInfo {
        identifier: "Toy",
        name: "Toy",
        description: "x' = -k x + u",
        author: "test",
        version: "1",
        generation_tool: "toy_model.rs",
        default_experiment: [0.0, 1.0, 0.01],
        state_tag: b"TOYSTAT\0",
        state_version: 3,
    };
    const STATES: &'static [&'static str] = &["x"];
    const DERIVATIVES: &'static [&'static str] = &["der_x"];

    fn variables() -> &'static [Var<Self>] {
        &VARIABLES
    }
    fn string_parameters() -> &'static [StringParam<Config>] {
        &STRINGS
    }
    fn terminate(&mut self) -> Result<(), FmuError> {
        self.terminated += 1;
        Ok(())
    }
    fn documentation() -> Documentation {
        Documentation {
            intro_html: "<p>A toy.</p>\n".into(),
            sections: vec![],
            refusals: &[("`k < 0`", "a negative rate")],
        }
    }
    fn default_inputs() -> Inputs {
        Inputs { u: 0.0 }
    }
    fn check_config(c: &Config) -> Result<(), FmuError> {
        if c.x0.abs() > 1e6 {
            return Err(FmuError::Model(format!("x0 = {} is too large", c.x0)));
        }
        Ok(())
    }
    fn check_inputs(_: &Inputs) -> Result<(), FmuError> {
        Ok(())
    }
    fn preview(c: &Config, inputs: Inputs, time: f64) -> Self {
        Toy {
            k: c.k,
            time,
            x: c.x0,
            inputs,
            terminated: 0,
        }
    }
    fn start(c: &Config, i: Inputs, t: f64) -> Result<(Self, Option<String>), FmuError> {
        Ok((Self::preview(c, i, t), Some("started".into())))
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn set_time(&mut self, time: f64) {
        self.time = time;
    }
    fn inputs(&self) -> &Inputs {
        &self.inputs
    }
    fn set_inputs(&mut self, inputs: Inputs) {
        self.inputs = inputs;
    }
    fn state(&self, _: usize) -> f64 {
        self.x
    }
    fn set_states(&mut self, x: &[f64]) {
        self.x = x[0];
    }
    fn derivatives(&self, dx: &mut [f64]) {
        dx[0] = -self.k * self.x + self.inputs.u;
    }
    fn do_step(&mut self, h: f64) -> Result<(), FmuError> {
        // Exact: x(t+h) = x* + (x − x*) e^(−k h) with x* = u/k (k > 0).
        let target = self.inputs.u / self.k;
        self.x = target + (self.x - target) * (-self.k * h).exp();
        self.time += h;
        Ok(())
    }
    fn completed_integrator_step(&mut self) {}
    fn last_successful_time(&self) -> f64 {
        self.time
    }
    fn time_resolution(_: &Config) -> f64 {
        1e-6
    }
    fn saved_times(s: &Saved) -> batwing_fmi::model::SavedTimes {
        batwing_fmi::model::SavedTimes {
            time: s.time,
            last_successful_time: s.time,
        }
    }
    fn save(&self) -> Saved {
        Saved {
            time: self.time,
            x: self.x,
            u: self.inputs.u,
        }
    }
    fn check_saved(s: &Saved, _: Kind) -> Result<(), FmuError> {
        batwing_fmi::fmu_state::finite("x", s.x)
    }
    fn restore(c: &Config, s: &Saved) -> Self {
        Toy {
            k: c.k,
            time: s.time,
            x: s.x,
            inputs: Inputs { u: s.u },
            terminated: 0,
        }
    }
}

/// The exported C functions compile for a second model too.
mod exported {
    batwing_fmi::export_fmi2!(super::Toy);
}

fn instantiate(kind: i32) -> fmi2Component {
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    };
    let guid = CString::new(xml::guid::<Toy>()).unwrap();
    let c = unsafe { common::instantiate::<Toy>(c"toy".as_ptr(), kind, guid.as_ptr(), &cb, 0) };
    assert!(!c.is_null());
    c
}

#[test]
fn a_toy_model_steps_saves_and_restores_through_the_framework() {
    let c = instantiate(FMI2_CO_SIMULATION);
    let (u, x, k) = (0, 1, 3);
    unsafe {
        assert_eq!(
            values::set_real::<Toy>(c, [k].as_ptr(), 1, [4.0].as_ptr()),
            FMI2_OK
        );
        assert_eq!(
            values::set_real::<Toy>(c, [k].as_ptr(), 1, [-1.0].as_ptr()),
            FMI2_ERROR,
            "below min"
        );
        assert_eq!(
            values::set_real::<Toy>(c, [u].as_ptr(), 1, [8.0].as_ptr()),
            FMI2_OK
        );
        assert_eq!(common::enter_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(common::exit_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(co_simulation::do_step::<Toy>(c, 0.0, 0.5), FMI2_OK);
        let mut v = [0.0];
        assert_eq!(
            values::get_real::<Toy>(c, [x].as_ptr(), 1, v.as_mut_ptr()),
            FMI2_OK
        );
        let want = 2.0 + (1.0 - 2.0) * (-2.0f64).exp();
        assert!((v[0] - want).abs() < 1e-15, "{} vs {want}", v[0]);
        // Save, serialise, step on, restore from the bytes: the saved value comes back.
        let mut st: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmu_states::get_fmu_state::<Toy>(c, &mut st), FMI2_OK);
        let mut size = 0;
        assert_eq!(
            fmu_states::serialized_fmu_state_size::<Toy>(c, st, &mut size),
            FMI2_OK
        );
        let mut bytes = vec![0u8; size];
        let p = bytes.as_mut_ptr() as *mut fmi2Byte;
        assert_eq!(
            fmu_states::serialize_fmu_state::<Toy>(c, st, p, size),
            FMI2_OK
        );
        assert_eq!(&bytes[..8], b"TOYSTAT\0");
        assert_eq!(bytes[8..12], 3u32.to_le_bytes());
        assert_eq!(co_simulation::do_step::<Toy>(c, 0.5, 0.5), FMI2_OK);
        let mut back: fmi2FMUstate = ptr::null_mut();
        let q = bytes.as_ptr() as *const fmi2Byte;
        assert_eq!(
            fmu_states::deserialize_fmu_state::<Toy>(c, q, size, &mut back),
            FMI2_OK
        );
        assert_eq!(fmu_states::set_fmu_state::<Toy>(c, back), FMI2_OK);
        assert_eq!(
            values::get_real::<Toy>(c, [x].as_ptr(), 1, v.as_mut_ptr()),
            FMI2_OK
        );
        assert_eq!(v[0], want);
        // A Model Exchange call on a Co-Simulation instance is refused.
        assert_eq!(model_exchange::set_time::<Toy>(c, 0.0), FMI2_ERROR);
        common::free_instance::<Toy>(c);
    }
}

#[test]
fn a_toy_model_has_its_own_derivatives_and_description() {
    let c = instantiate(FMI2_MODEL_EXCHANGE);
    unsafe {
        assert_eq!(common::enter_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(common::exit_initialization_mode::<Toy>(c), FMI2_OK);
        let mut dx = [0.0];
        assert_eq!(
            model_exchange::get_derivatives::<Toy>(c, dx.as_mut_ptr(), 1),
            FMI2_OK
        );
        assert_eq!(dx[0], -2.0, "x' = -k x0 with the defaults");
        let mut two = [0.0; 2];
        assert_eq!(
            model_exchange::get_derivatives::<Toy>(c, two.as_mut_ptr(), 2),
            FMI2_ERROR,
            "one state"
        );
        common::free_instance::<Toy>(c);
    }
    let md = xml::model_description::<Toy>();
    assert!(md.contains("modelName=\"Toy\"") && md.contains("modelIdentifier=\"Toy\""));
    assert!(
        md.contains("derivative=\"2\""),
        "der_x is the derivative of x"
    );
    assert!(md.contains("<Unit name=\"Hz\">"));
    assert_ne!(xml::guid::<Toy>(), "", "a GUID of its own");
    let page = batwing_fmi::fmi2::doc::index_html::<Toy>();
    assert!(page.contains("<title>Toy FMU</title>") && page.contains("a negative rate"));
}

/// Value references of the toy's String parameter and of the `terminated` local.
const LABEL: u32 = 6;
const TERMINATED: u32 = 5;

/// fmi2GetString of `vr`, the status and the text.
unsafe fn get_label(c: fmi2Component, vr: u32) -> (fmi2Status, Option<String>) {
    let mut p: fmi2String = ptr::null();
    let s = unsafe { values::get_string::<Toy>(c, [vr].as_ptr(), 1, &mut p) };
    let text = (!p.is_null()).then(|| {
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_str()
            .unwrap()
            .to_owned()
    });
    (s, text)
}

#[test]
#[allow(
    clippy::too_many_lines,
    reason = "one call sequence, a refusal per line"
)]
fn string_parameters_are_set_and_read_and_refused_with_reasons() {
    let c = instantiate(FMI2_CO_SIMULATION);
    unsafe {
        // Set before initialisation; read (FMI 2.0 reads nothing before it) in
        // initialisation mode, from a copy the FMU keeps.
        let first = c"first".as_ptr();
        assert_eq!(
            values::set_string::<Toy>(c, [LABEL].as_ptr(), 1, &first),
            FMI2_OK
        );
        assert_eq!(
            get_label(c, LABEL).0,
            FMI2_ERROR,
            "not in state Instantiated"
        );
        assert_eq!(common::enter_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(get_label(c, LABEL), (FMI2_OK, Some("first".into())));
        let v = c"rig 7 – ψ".as_ptr();
        assert_eq!(
            values::set_string::<Toy>(c, [LABEL].as_ptr(), 1, &v),
            FMI2_OK
        );
        assert_eq!(get_label(c, LABEL), (FMI2_OK, Some("rig 7 – ψ".into())));
        // Refused, each changing nothing: a NULL value, a NULL array, bad UTF-8, the
        // value reference of a Real, an unknown one, and a Real set on the String's vr.
        let null: fmi2String = ptr::null();
        assert_eq!(
            values::set_string::<Toy>(c, [LABEL].as_ptr(), 1, &null),
            FMI2_ERROR
        );
        assert_eq!(
            values::set_string::<Toy>(c, [LABEL].as_ptr(), 1, ptr::null()),
            FMI2_ERROR
        );
        assert_eq!(values::set_string::<Toy>(c, ptr::null(), 1, &v), FMI2_ERROR);
        let bad = [0xffu8, 0xfe, 0];
        let bad_p = bad.as_ptr() as fmi2String;
        assert_eq!(
            values::set_string::<Toy>(c, [LABEL].as_ptr(), 1, &bad_p),
            FMI2_ERROR
        );
        assert_eq!(
            values::set_string::<Toy>(c, [3].as_ptr(), 1, &v),
            FMI2_ERROR
        );
        assert_eq!(
            values::set_string::<Toy>(c, [99].as_ptr(), 1, &v),
            FMI2_ERROR
        );
        assert_eq!(
            values::set_real::<Toy>(c, [LABEL].as_ptr(), 1, [1.0].as_ptr()),
            FMI2_ERROR
        );
        let mut r = [0.0];
        assert_eq!(
            values::get_real::<Toy>(c, [LABEL].as_ptr(), 1, r.as_mut_ptr()),
            FMI2_ERROR
        );
        assert_eq!(get_label(c, 3).0, FMI2_ERROR, "a Real's vr is no String");
        let mut out: fmi2String = ptr::null();
        assert_eq!(
            values::get_string::<Toy>(c, ptr::null(), 1, &mut out),
            FMI2_ERROR
        );
        assert_eq!(
            values::get_string::<Toy>(c, [LABEL].as_ptr(), 1, ptr::null_mut()),
            FMI2_ERROR
        );
        assert_eq!(get_label(c, LABEL), (FMI2_OK, Some("rig 7 – ψ".into())));
        // Fixed after initialisation.
        assert_eq!(common::exit_initialization_mode::<Toy>(c), FMI2_OK);
        let w = c"later".as_ptr();
        assert_eq!(
            values::set_string::<Toy>(c, [LABEL].as_ptr(), 1, &w),
            FMI2_ERROR
        );
        assert_eq!(get_label(c, LABEL), (FMI2_OK, Some("rig 7 – ψ".into())));
        // Reset brings the start value back.
        assert_eq!(common::reset::<Toy>(c), FMI2_OK);
        assert_eq!(common::enter_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(get_label(c, LABEL), (FMI2_OK, Some("toy".into())));
        common::free_instance::<Toy>(c);
    }
    let md = xml::model_description::<Toy>();
    assert!(
        md.contains("<ScalarVariable name=\"label\" valueReference=\"6\" description=\"A label\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\">\n      <String start=\"toy\"/>"),
        "{md}"
    );
}

#[test]
fn terminate_reaches_the_model_once() {
    let c = instantiate(FMI2_CO_SIMULATION);
    unsafe {
        assert_eq!(common::enter_initialization_mode::<Toy>(c), FMI2_OK);
        assert_eq!(common::exit_initialization_mode::<Toy>(c), FMI2_OK);
        let mut v = [0.0];
        assert_eq!(
            values::get_real::<Toy>(c, [TERMINATED].as_ptr(), 1, v.as_mut_ptr()),
            FMI2_OK
        );
        assert_eq!(v[0], 0.0);
        assert_eq!(common::terminate::<Toy>(c), FMI2_OK);
        assert_eq!(
            values::get_real::<Toy>(c, [TERMINATED].as_ptr(), 1, v.as_mut_ptr()),
            FMI2_OK
        );
        assert_eq!(v[0], 1.0, "the hook ran");
        assert_eq!(common::terminate::<Toy>(c), FMI2_ERROR, "not twice");
        assert_eq!(
            values::get_real::<Toy>(c, [TERMINATED].as_ptr(), 1, v.as_mut_ptr()),
            FMI2_OK
        );
        assert_eq!(v[0], 1.0);
        common::free_instance::<Toy>(c);
    }
}
