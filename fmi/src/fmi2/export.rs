//! [`crate::export_fmi2!`]: the 44 C functions of FMI 2.0 for one model, each a one-line call of
//! the framework's generic function of the same name; and [`EXPORTED`], their names.

/// Defines the 44 `#[no_mangle] extern "C"` functions of FMI 2.0 for the model type given
/// (a type implementing [`crate::Model`]), in the module it is invoked in. Invoke it once
/// per cdylib: the C names are global.
#[macro_export]
macro_rules! export_fmi2 {
    ($m:ty) => {
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetTypesPlatform`.
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::os::raw::c_char {
            $crate::fmi2::common::get_types_platform()
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetVersion`.
        pub extern "C" fn fmi2GetVersion() -> *const ::std::os::raw::c_char {
            $crate::fmi2::common::get_version()
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetDebugLogging`.
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::fmi2::ffi::fmi2Component,
            loggingOn: $crate::fmi2::ffi::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::fmi2::ffi::fmi2String,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::common::set_debug_logging::<$m>(c, loggingOn, nCategories, categories)
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2Instantiate`.
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::fmi2::ffi::fmi2String,
            fmuType: ::std::os::raw::c_int,
            fmuGUID: $crate::fmi2::ffi::fmi2String,
            _fmuResourceLocation: $crate::fmi2::ffi::fmi2String,
            functions: *const $crate::fmi2::ffi::fmi2CallbackFunctions,
            _visible: $crate::fmi2::ffi::fmi2Boolean,
            loggingOn: $crate::fmi2::ffi::fmi2Boolean,
        ) -> $crate::fmi2::ffi::fmi2Component {
            unsafe {
                $crate::fmi2::common::instantiate::<$m>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    functions,
                    loggingOn,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2FreeInstance`.
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::fmi2::ffi::fmi2Component) {
            unsafe { $crate::fmi2::common::free_instance::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetupExperiment`.
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::fmi2::ffi::fmi2Component,
            _toleranceDefined: $crate::fmi2::ffi::fmi2Boolean,
            _tolerance: $crate::fmi2::ffi::fmi2Real,
            startTime: $crate::fmi2::ffi::fmi2Real,
            stopTimeDefined: $crate::fmi2::ffi::fmi2Boolean,
            stopTime: $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::common::setup_experiment::<$m>(
                    c,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2EnterInitializationMode`.
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::fmi2::ffi::fmi2Component,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::common::enter_initialization_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2ExitInitializationMode`.
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::fmi2::ffi::fmi2Component,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::common::exit_initialization_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2Terminate`.
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::fmi2::ffi::fmi2Component,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::common::terminate::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2Reset`.
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::fmi2::ffi::fmi2Component,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::common::reset::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetReal`.
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::get_real::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetInteger`.
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::ffi::fmi2Integer,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::get_integer::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetBoolean`.
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::ffi::fmi2Boolean,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::get_boolean::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetString`.
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::ffi::fmi2String,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::get_string::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetReal`.
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::set_real::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetInteger`.
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::ffi::fmi2Integer,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::set_integer::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetBoolean`.
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::ffi::fmi2Boolean,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::set_boolean::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetString`.
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::fmi2::ffi::fmi2Component,
            vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::ffi::fmi2String,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::values::set_string::<$m>(c, vr, nvr, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetFMUstate`.
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::fmi2::ffi::fmi2Component,
            state: *mut $crate::fmi2::ffi::fmi2FMUstate,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::fmu_states::get_fmu_state::<$m>(c, state) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetFMUstate`.
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::fmi2::ffi::fmi2Component,
            state: $crate::fmi2::ffi::fmi2FMUstate,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::fmu_states::set_fmu_state::<$m>(c, state) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2FreeFMUstate`.
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::fmi2::ffi::fmi2Component,
            state: *mut $crate::fmi2::ffi::fmi2FMUstate,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::fmu_states::free_fmu_state::<$m>(c, state) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SerializedFMUstateSize`.
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::fmi2::ffi::fmi2Component,
            state: $crate::fmi2::ffi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::fmu_states::serialized_fmu_state_size::<$m>(c, state, size) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SerializeFMUstate`.
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::fmi2::ffi::fmi2Component,
            state: $crate::fmi2::ffi::fmi2FMUstate,
            serializedState: *mut $crate::fmi2::ffi::fmi2Byte,
            size: usize,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::fmu_states::serialize_fmu_state::<$m>(c, state, serializedState, size)
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2DeSerializeFMUstate`.
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::fmi2::ffi::fmi2Component,
            serializedState: *const $crate::fmi2::ffi::fmi2Byte,
            size: usize,
            state: *mut $crate::fmi2::ffi::fmi2FMUstate,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::fmu_states::deserialize_fmu_state::<$m>(
                    c,
                    serializedState,
                    size,
                    state,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetDirectionalDerivative`.
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::fmi2::ffi::fmi2Component,
            vUnknown_ref: *const $crate::fmi2::ffi::fmi2ValueReference,
            nUnknown: usize,
            vKnown_ref: *const $crate::fmi2::ffi::fmi2ValueReference,
            nKnown: usize,
            dvKnown: *const $crate::fmi2::ffi::fmi2Real,
            dvUnknown: *mut $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::common::get_directional_derivative::<$m>(
                    c,
                    (vUnknown_ref, nUnknown),
                    (vKnown_ref, nKnown),
                    dvKnown,
                    dvUnknown,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2EnterEventMode`.
        pub unsafe extern "C" fn fmi2EnterEventMode(
            c: $crate::fmi2::ffi::fmi2Component,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::enter_event_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2NewDiscreteStates`.
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: $crate::fmi2::ffi::fmi2Component,
            info: *mut $crate::fmi2::ffi::fmi2EventInfo,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::new_discrete_states::<$m>(c, info) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2EnterContinuousTimeMode`.
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(
            c: $crate::fmi2::ffi::fmi2Component,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::enter_continuous_time_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2CompletedIntegratorStep`.
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: $crate::fmi2::ffi::fmi2Component,
            _noSetFMUStatePriorToCurrentPoint: $crate::fmi2::ffi::fmi2Boolean,
            enterEventMode: *mut $crate::fmi2::ffi::fmi2Boolean,
            terminateSimulation: *mut $crate::fmi2::ffi::fmi2Boolean,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::model_exchange::completed_integrator_step::<$m>(
                    c,
                    enterEventMode,
                    terminateSimulation,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetTime`.
        pub unsafe extern "C" fn fmi2SetTime(
            c: $crate::fmi2::ffi::fmi2Component,
            time: $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::set_time::<$m>(c, time) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetContinuousStates`.
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: $crate::fmi2::ffi::fmi2Component,
            x: *const $crate::fmi2::ffi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::set_continuous_states::<$m>(c, x, nx) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetDerivatives`.
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: $crate::fmi2::ffi::fmi2Component,
            derivatives: *mut $crate::fmi2::ffi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::get_derivatives::<$m>(c, derivatives, nx) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetEventIndicators`.
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: $crate::fmi2::ffi::fmi2Component,
            _eventIndicators: *mut $crate::fmi2::ffi::fmi2Real,
            ni: usize,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::get_event_indicators::<$m>(c, ni) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetContinuousStates`.
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: $crate::fmi2::ffi::fmi2Component,
            x: *mut $crate::fmi2::ffi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::model_exchange::get_continuous_states::<$m>(c, x, nx) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetNominalsOfContinuousStates`.
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: $crate::fmi2::ffi::fmi2Component,
            x_nominal: *mut $crate::fmi2::ffi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::model_exchange::get_nominals_of_continuous_states::<$m>(
                    c, x_nominal, nx,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2SetRealInputDerivatives`.
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::fmi2::ffi::fmi2Component,
            _vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2::ffi::fmi2Integer,
            _value: *const $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::set_real_input_derivatives::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetRealOutputDerivatives`.
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::fmi2::ffi::fmi2Component,
            _vr: *const $crate::fmi2::ffi::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2::ffi::fmi2Integer,
            _value: *mut $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::get_real_output_derivatives::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2DoStep`.
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::fmi2::ffi::fmi2Component,
            currentCommunicationPoint: $crate::fmi2::ffi::fmi2Real,
            communicationStepSize: $crate::fmi2::ffi::fmi2Real,
            _noSetFMUStatePriorToCurrentPoint: $crate::fmi2::ffi::fmi2Boolean,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe {
                $crate::fmi2::co_simulation::do_step::<$m>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2CancelStep`.
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::fmi2::ffi::fmi2Component,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::cancel_step::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetStatus`.
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::fmi2::ffi::fmi2Component,
            s: ::std::os::raw::c_int,
            value: *mut $crate::fmi2::ffi::fmi2Status,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::get_status::<$m>(c, s, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetRealStatus`.
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::fmi2::ffi::fmi2Component,
            s: ::std::os::raw::c_int,
            value: *mut $crate::fmi2::ffi::fmi2Real,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::get_real_status::<$m>(c, s, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetIntegerStatus`.
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::fmi2::ffi::fmi2Component,
            s: ::std::os::raw::c_int,
            value: *mut $crate::fmi2::ffi::fmi2Integer,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::get_integer_status::<$m>(c, s, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetBooleanStatus`.
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::fmi2::ffi::fmi2Component,
            s: ::std::os::raw::c_int,
            value: *mut $crate::fmi2::ffi::fmi2Boolean,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::get_boolean_status::<$m>(c, s, value) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        /// FMI 2.0 `fmi2GetStringStatus`.
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::fmi2::ffi::fmi2Component,
            s: ::std::os::raw::c_int,
            value: *mut $crate::fmi2::ffi::fmi2String,
        ) -> $crate::fmi2::ffi::fmi2Status {
            unsafe { $crate::fmi2::co_simulation::get_string_status::<$m>(c, s, value) }
        }
    };
}

/// The names of the 44 functions [`crate::export_fmi2!`] defines.
pub const EXPORTED: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
