//! [`crate::export_fmi3!`]: the C functions of FMI 3.0 for one model, each a one-line call of
//! the framework's generic function; and [`EXPORTED`], their names.

/// Defines the `#[no_mangle] extern "C"` functions of FMI 3.0 (every function of
/// `fmi3Functions.h`) for the model type given (a type implementing
/// [`crate::fmi3::Fmi3Model`]), in the module it is invoked in. Invoke it once per cdylib.
#[macro_export]
macro_rules! export_fmi3 {
    ($m:ty) => {
        use $crate::fmi3::ffi as __f3;
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetVersion`.
        pub extern "C" fn fmi3GetVersion() -> *const ::std::os::raw::c_char {
            $crate::fmi3::common::get_version()
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetDebugLogging`.
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            c: __f3::fmi3Instance,
            loggingOn: __f3::fmi3Boolean,
            nCategories: usize,
            categories: *const __f3::fmi3String,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::common::set_debug_logging::<$m>(c, loggingOn, nCategories, categories)
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3InstantiateModelExchange`.
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            instanceName: __f3::fmi3String,
            instantiationToken: __f3::fmi3String,
            _resourcePath: __f3::fmi3String,
            _visible: __f3::fmi3Boolean,
            loggingOn: __f3::fmi3Boolean,
            instanceEnvironment: __f3::fmi3InstanceEnvironment,
            logMessage: __f3::fmi3LogMessageCallback,
        ) -> __f3::fmi3Instance {
            unsafe {
                $crate::fmi3::common::instantiate::<$m>(
                    $crate::Kind::ModelExchange,
                    instanceName,
                    instantiationToken,
                    loggingOn,
                    instanceEnvironment,
                    logMessage,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3InstantiateCoSimulation`.
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instanceName: __f3::fmi3String,
            instantiationToken: __f3::fmi3String,
            _resourcePath: __f3::fmi3String,
            _visible: __f3::fmi3Boolean,
            loggingOn: __f3::fmi3Boolean,
            eventModeUsed: __f3::fmi3Boolean,
            earlyReturnAllowed: __f3::fmi3Boolean,
            _requiredIntermediateVariables: *const __f3::fmi3ValueReference,
            nRequiredIntermediateVariables: usize,
            instanceEnvironment: __f3::fmi3InstanceEnvironment,
            logMessage: __f3::fmi3LogMessageCallback,
            _intermediateUpdate: __f3::fmi3IntermediateUpdateCallback,
        ) -> __f3::fmi3Instance {
            unsafe {
                $crate::fmi3::common::instantiate_co_simulation::<$m>(
                    instanceName,
                    instantiationToken,
                    loggingOn,
                    eventModeUsed,
                    earlyReturnAllowed,
                    nRequiredIntermediateVariables,
                    instanceEnvironment,
                    logMessage,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3InstantiateScheduledExecution`.
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            _instanceName: __f3::fmi3String,
            _instantiationToken: __f3::fmi3String,
            _resourcePath: __f3::fmi3String,
            _visible: __f3::fmi3Boolean,
            _loggingOn: __f3::fmi3Boolean,
            instanceEnvironment: __f3::fmi3InstanceEnvironment,
            logMessage: __f3::fmi3LogMessageCallback,
            _clockUpdate: __f3::fmi3ClockUpdateCallback,
            _lockPreemption: __f3::fmi3PreemptionCallback,
            _unlockPreemption: __f3::fmi3PreemptionCallback,
        ) -> __f3::fmi3Instance {
            unsafe {
                $crate::fmi3::common::instantiate_scheduled_execution(
                    instanceEnvironment,
                    logMessage,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3FreeInstance`.
        pub unsafe extern "C" fn fmi3FreeInstance(c: __f3::fmi3Instance) {
            unsafe { $crate::fmi3::common::free_instance::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3EnterInitializationMode`.
        pub unsafe extern "C" fn fmi3EnterInitializationMode(
            c: __f3::fmi3Instance,
            _toleranceDefined: __f3::fmi3Boolean,
            _tolerance: f64,
            startTime: f64,
            stopTimeDefined: __f3::fmi3Boolean,
            stopTime: f64,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::common::enter_initialization_mode::<$m>(
                    c,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3ExitInitializationMode`.
        pub unsafe extern "C" fn fmi3ExitInitializationMode(
            c: __f3::fmi3Instance,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::exit_initialization_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3EnterEventMode`.
        pub unsafe extern "C" fn fmi3EnterEventMode(c: __f3::fmi3Instance) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::model_exchange::enter_event_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3Terminate`.
        pub unsafe extern "C" fn fmi3Terminate(c: __f3::fmi3Instance) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::terminate::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3Reset`.
        pub unsafe extern "C" fn fmi3Reset(c: __f3::fmi3Instance) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::reset::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3EnterContinuousTimeMode`.
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
            c: __f3::fmi3Instance,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::model_exchange::enter_continuous_time_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3EvaluateDiscreteStates`.
        pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
            c: __f3::fmi3Instance,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::model_exchange::evaluate_discrete_states::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3EnterStepMode`.
        pub unsafe extern "C" fn fmi3EnterStepMode(c: __f3::fmi3Instance) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::co_simulation::enter_step_mode::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetFloat64`.
        pub unsafe extern "C" fn fmi3GetFloat64(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *mut f64,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::values::get_float64::<$m>(c, vr, nvr, values, nValues) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetFloat64`.
        pub unsafe extern "C" fn fmi3SetFloat64(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *const f64,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::values::set_float64::<$m>(c, vr, nvr, values, nValues) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetInt32`.
        pub unsafe extern "C" fn fmi3GetInt32(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *mut i32,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::get_as::<$m, _>(
                    c,
                    "fmi3GetInt32",
                    $crate::fmi3::values::Type3::Int32,
                    (vr, nvr),
                    (values, nValues),
                    |v| v as i32,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetInt32`.
        pub unsafe extern "C" fn fmi3SetInt32(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *const i32,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::set_as::<$m, _>(
                    c,
                    "fmi3SetInt32",
                    $crate::fmi3::values::Type3::Int32,
                    (vr, nvr),
                    (values, nValues),
                    |v| v as f64,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetUInt64`.
        pub unsafe extern "C" fn fmi3GetUInt64(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *mut u64,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::get_as::<$m, _>(
                    c,
                    "fmi3GetUInt64",
                    $crate::fmi3::values::Type3::UInt64,
                    (vr, nvr),
                    (values, nValues),
                    |v| v as u64,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetUInt64`.
        pub unsafe extern "C" fn fmi3SetUInt64(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *const u64,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::set_as::<$m, _>(
                    c,
                    "fmi3SetUInt64",
                    $crate::fmi3::values::Type3::UInt64,
                    (vr, nvr),
                    (values, nValues),
                    |v| v as f64,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetBoolean`.
        pub unsafe extern "C" fn fmi3GetBoolean(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *mut __f3::fmi3Boolean,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::get_as::<$m, _>(
                    c,
                    "fmi3GetBoolean",
                    $crate::fmi3::values::Type3::Boolean,
                    (vr, nvr),
                    (values, nValues),
                    |v| (v != 0.0) as u8,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetBoolean`.
        pub unsafe extern "C" fn fmi3SetBoolean(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            values: *const __f3::fmi3Boolean,
            nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::set_as::<$m, _>(
                    c,
                    "fmi3SetBoolean",
                    $crate::fmi3::values::Type3::Boolean,
                    (vr, nvr),
                    (values, nValues),
                    |v| (v != 0) as u8 as f64,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetFloat32`.
        pub unsafe extern "C" fn fmi3GetFloat32(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut f32,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetFloat32",
                    $crate::fmi3::calls::Func::GetValues,
                    "Float32",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetFloat32`.
        pub unsafe extern "C" fn fmi3SetFloat32(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const f32,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetFloat32",
                    $crate::fmi3::calls::Func::SetValues,
                    "Float32",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetInt8`.
        pub unsafe extern "C" fn fmi3GetInt8(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut i8,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetInt8",
                    $crate::fmi3::calls::Func::GetValues,
                    "Int8",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetInt8`.
        pub unsafe extern "C" fn fmi3SetInt8(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const i8,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetInt8",
                    $crate::fmi3::calls::Func::SetValues,
                    "Int8",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetUInt8`.
        pub unsafe extern "C" fn fmi3GetUInt8(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut u8,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetUInt8",
                    $crate::fmi3::calls::Func::GetValues,
                    "UInt8",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetUInt8`.
        pub unsafe extern "C" fn fmi3SetUInt8(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const u8,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetUInt8",
                    $crate::fmi3::calls::Func::SetValues,
                    "UInt8",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetInt16`.
        pub unsafe extern "C" fn fmi3GetInt16(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut i16,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetInt16",
                    $crate::fmi3::calls::Func::GetValues,
                    "Int16",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetInt16`.
        pub unsafe extern "C" fn fmi3SetInt16(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const i16,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetInt16",
                    $crate::fmi3::calls::Func::SetValues,
                    "Int16",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetUInt16`.
        pub unsafe extern "C" fn fmi3GetUInt16(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut u16,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetUInt16",
                    $crate::fmi3::calls::Func::GetValues,
                    "UInt16",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetUInt16`.
        pub unsafe extern "C" fn fmi3SetUInt16(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const u16,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetUInt16",
                    $crate::fmi3::calls::Func::SetValues,
                    "UInt16",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetUInt32`.
        pub unsafe extern "C" fn fmi3GetUInt32(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut u32,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetUInt32",
                    $crate::fmi3::calls::Func::GetValues,
                    "UInt32",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetUInt32`.
        pub unsafe extern "C" fn fmi3SetUInt32(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const u32,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetUInt32",
                    $crate::fmi3::calls::Func::SetValues,
                    "UInt32",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetInt64`.
        pub unsafe extern "C" fn fmi3GetInt64(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut i64,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetInt64",
                    $crate::fmi3::calls::Func::GetValues,
                    "Int64",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetInt64`.
        pub unsafe extern "C" fn fmi3SetInt64(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const i64,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetInt64",
                    $crate::fmi3::calls::Func::SetValues,
                    "Int64",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetString`.
        pub unsafe extern "C" fn fmi3GetString(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut __f3::fmi3String,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetString",
                    $crate::fmi3::calls::Func::GetValues,
                    "String",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetString`.
        pub unsafe extern "C" fn fmi3SetString(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const __f3::fmi3String,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetString",
                    $crate::fmi3::calls::Func::SetValues,
                    "String",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetBinary`.
        pub unsafe extern "C" fn fmi3GetBinary(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _valueSizes: *mut usize,
            _values: *mut __f3::fmi3Binary,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetBinary",
                    $crate::fmi3::calls::Func::GetValues,
                    "Binary",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetBinary`.
        pub unsafe extern "C" fn fmi3SetBinary(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _valueSizes: *const usize,
            _values: *const __f3::fmi3Binary,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetBinary",
                    $crate::fmi3::calls::Func::SetValues,
                    "Binary",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetClock`.
        pub unsafe extern "C" fn fmi3GetClock(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *mut __f3::fmi3Clock,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3GetClock",
                    $crate::fmi3::calls::Func::GetValues,
                    "Clock",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetClock`.
        pub unsafe extern "C" fn fmi3SetClock(
            c: __f3::fmi3Instance,
            vr: *const __f3::fmi3ValueReference,
            nvr: usize,
            _values: *const __f3::fmi3Clock,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::values::none_of::<$m>(
                    c,
                    "fmi3SetClock",
                    $crate::fmi3::calls::Func::SetValues,
                    "Clock",
                    vr,
                    nvr,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetNumberOfVariableDependencies`.
        pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
            c: __f3::fmi3Instance,
            valueReference: __f3::fmi3ValueReference,
            nDependencies: *mut usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::derivatives::number_of_dependencies::<$m>(
                    c,
                    valueReference,
                    nDependencies,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetVariableDependencies`.
        pub unsafe extern "C" fn fmi3GetVariableDependencies(
            c: __f3::fmi3Instance,
            dependent: __f3::fmi3ValueReference,
            elementIndicesOfDependent: *mut usize,
            independents: *mut __f3::fmi3ValueReference,
            elementIndicesOfIndependents: *mut usize,
            dependencyKinds: *mut __f3::fmi3DependencyKind,
            nDependencies: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::derivatives::variable_dependencies::<$m>(
                    c,
                    dependent,
                    elementIndicesOfDependent,
                    independents,
                    elementIndicesOfIndependents,
                    dependencyKinds,
                    nDependencies,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetFMUState`.
        pub unsafe extern "C" fn fmi3GetFMUState(
            c: __f3::fmi3Instance,
            FMUState: *mut __f3::fmi3FMUState,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::fmu_states::get_fmu_state::<$m>(c, FMUState) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetFMUState`.
        pub unsafe extern "C" fn fmi3SetFMUState(
            c: __f3::fmi3Instance,
            FMUState: __f3::fmi3FMUState,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::fmu_states::set_fmu_state::<$m>(c, FMUState) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3FreeFMUState`.
        pub unsafe extern "C" fn fmi3FreeFMUState(
            c: __f3::fmi3Instance,
            FMUState: *mut __f3::fmi3FMUState,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::fmu_states::free_fmu_state::<$m>(c, FMUState) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SerializedFMUStateSize`.
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            c: __f3::fmi3Instance,
            FMUState: __f3::fmi3FMUState,
            size: *mut usize,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::fmu_states::serialized_fmu_state_size::<$m>(c, FMUState, size) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SerializeFMUState`.
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            c: __f3::fmi3Instance,
            FMUState: __f3::fmi3FMUState,
            serializedState: *mut __f3::fmi3Byte,
            size: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::fmu_states::serialize_fmu_state::<$m>(
                    c,
                    FMUState,
                    serializedState,
                    size,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3DeserializeFMUState`.
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            c: __f3::fmi3Instance,
            serializedState: *const __f3::fmi3Byte,
            size: usize,
            FMUState: *mut __f3::fmi3FMUState,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::fmu_states::deserialize_fmu_state::<$m>(
                    c,
                    serializedState,
                    size,
                    FMUState,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetDirectionalDerivative`.
        pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
            c: __f3::fmi3Instance,
            unknowns: *const __f3::fmi3ValueReference,
            nUnknowns: usize,
            knowns: *const __f3::fmi3ValueReference,
            nKnowns: usize,
            seed: *const f64,
            nSeed: usize,
            sensitivity: *mut f64,
            nSensitivity: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::derivatives::derivative::<$m>(
                    c,
                    false,
                    (unknowns, nUnknowns),
                    (knowns, nKnowns),
                    (seed, nSeed),
                    (sensitivity, nSensitivity),
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetAdjointDerivative`.
        pub unsafe extern "C" fn fmi3GetAdjointDerivative(
            c: __f3::fmi3Instance,
            unknowns: *const __f3::fmi3ValueReference,
            nUnknowns: usize,
            knowns: *const __f3::fmi3ValueReference,
            nKnowns: usize,
            seed: *const f64,
            nSeed: usize,
            sensitivity: *mut f64,
            nSensitivity: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::derivatives::derivative::<$m>(
                    c,
                    true,
                    (unknowns, nUnknowns),
                    (knowns, nKnowns),
                    (seed, nSeed),
                    (sensitivity, nSensitivity),
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3EnterConfigurationMode`.
        pub unsafe extern "C" fn fmi3EnterConfigurationMode(
            c: __f3::fmi3Instance,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3EnterConfigurationMode") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3ExitConfigurationMode`.
        pub unsafe extern "C" fn fmi3ExitConfigurationMode(
            c: __f3::fmi3Instance,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3ExitConfigurationMode") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetIntervalDecimal`.
        pub unsafe extern "C" fn fmi3GetIntervalDecimal(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _intervals: *mut f64,
            _qualifiers: *mut __f3::fmi3IntervalQualifier,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3GetIntervalDecimal") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetIntervalFraction`.
        pub unsafe extern "C" fn fmi3GetIntervalFraction(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _counters: *mut u64,
            _resolutions: *mut u64,
            _qualifiers: *mut __f3::fmi3IntervalQualifier,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3GetIntervalFraction") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetShiftDecimal`.
        pub unsafe extern "C" fn fmi3GetShiftDecimal(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _shifts: *mut f64,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3GetShiftDecimal") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetShiftFraction`.
        pub unsafe extern "C" fn fmi3GetShiftFraction(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _counters: *mut u64,
            _resolutions: *mut u64,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3GetShiftFraction") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetIntervalDecimal`.
        pub unsafe extern "C" fn fmi3SetIntervalDecimal(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _intervals: *const f64,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3SetIntervalDecimal") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetIntervalFraction`.
        pub unsafe extern "C" fn fmi3SetIntervalFraction(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _counters: *const u64,
            _resolutions: *const u64,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3SetIntervalFraction") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetShiftDecimal`.
        pub unsafe extern "C" fn fmi3SetShiftDecimal(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _shifts: *const f64,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3SetShiftDecimal") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetShiftFraction`.
        pub unsafe extern "C" fn fmi3SetShiftFraction(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _counters: *const u64,
            _resolutions: *const u64,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3SetShiftFraction") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3ActivateModelPartition`.
        pub unsafe extern "C" fn fmi3ActivateModelPartition(
            c: __f3::fmi3Instance,
            _clockReference: __f3::fmi3ValueReference,
            _activationTime: f64,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::common::not_provided::<$m>(c, "fmi3ActivateModelPartition") }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3UpdateDiscreteStates`.
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            c: __f3::fmi3Instance,
            discreteStatesNeedUpdate: *mut __f3::fmi3Boolean,
            terminateSimulation: *mut __f3::fmi3Boolean,
            nominalsOfContinuousStatesChanged: *mut __f3::fmi3Boolean,
            valuesOfContinuousStatesChanged: *mut __f3::fmi3Boolean,
            nextEventTimeDefined: *mut __f3::fmi3Boolean,
            nextEventTime: *mut f64,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::model_exchange::update_discrete_states::<$m>(
                    c,
                    discreteStatesNeedUpdate,
                    terminateSimulation,
                    nominalsOfContinuousStatesChanged,
                    valuesOfContinuousStatesChanged,
                    nextEventTimeDefined,
                    nextEventTime,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3CompletedIntegratorStep`.
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            c: __f3::fmi3Instance,
            _noSetFMUStatePriorToCurrentPoint: __f3::fmi3Boolean,
            enterEventMode: *mut __f3::fmi3Boolean,
            terminateSimulation: *mut __f3::fmi3Boolean,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::model_exchange::completed_integrator_step::<$m>(
                    c,
                    enterEventMode,
                    terminateSimulation,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetTime`.
        pub unsafe extern "C" fn fmi3SetTime(c: __f3::fmi3Instance, time: f64) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::model_exchange::set_time::<$m>(c, time) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3SetContinuousStates`.
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            c: __f3::fmi3Instance,
            continuousStates: *const f64,
            nContinuousStates: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::model_exchange::set_continuous_states::<$m>(
                    c,
                    continuousStates,
                    nContinuousStates,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetContinuousStateDerivatives`.
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            c: __f3::fmi3Instance,
            derivatives: *mut f64,
            nContinuousStates: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::model_exchange::get_derivatives::<$m>(
                    c,
                    derivatives,
                    nContinuousStates,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetEventIndicators`.
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            c: __f3::fmi3Instance,
            _eventIndicators: *mut f64,
            nEventIndicators: usize,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::model_exchange::get_event_indicators::<$m>(c, nEventIndicators) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetContinuousStates`.
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            c: __f3::fmi3Instance,
            continuousStates: *mut f64,
            nContinuousStates: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::model_exchange::get_continuous_states::<$m>(
                    c,
                    continuousStates,
                    nContinuousStates,
                )
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetNominalsOfContinuousStates`.
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            c: __f3::fmi3Instance,
            nominals: *mut f64,
            nContinuousStates: usize,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::model_exchange::get_nominals::<$m>(c, nominals, nContinuousStates)
            }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetNumberOfEventIndicators`.
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            c: __f3::fmi3Instance,
            nEventIndicators: *mut usize,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::model_exchange::number_of::<$m>(c, true, nEventIndicators) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetNumberOfContinuousStates`.
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            c: __f3::fmi3Instance,
            nContinuousStates: *mut usize,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::model_exchange::number_of::<$m>(c, false, nContinuousStates) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3GetOutputDerivatives`.
        pub unsafe extern "C" fn fmi3GetOutputDerivatives(
            c: __f3::fmi3Instance,
            _vr: *const __f3::fmi3ValueReference,
            _nvr: usize,
            _orders: *const i32,
            _values: *mut f64,
            _nValues: usize,
        ) -> __f3::fmi3Status {
            unsafe { $crate::fmi3::co_simulation::get_output_derivatives::<$m>(c) }
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
        /// FMI 3.0 `fmi3DoStep`.
        pub unsafe extern "C" fn fmi3DoStep(
            c: __f3::fmi3Instance,
            currentCommunicationPoint: f64,
            communicationStepSize: f64,
            _noSetFMUStatePriorToCurrentPoint: __f3::fmi3Boolean,
            eventHandlingNeeded: *mut __f3::fmi3Boolean,
            terminateSimulation: *mut __f3::fmi3Boolean,
            earlyReturn: *mut __f3::fmi3Boolean,
            lastSuccessfulTime: *mut f64,
        ) -> __f3::fmi3Status {
            unsafe {
                $crate::fmi3::co_simulation::do_step::<$m>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    (
                        eventHandlingNeeded,
                        terminateSimulation,
                        earlyReturn,
                        lastSuccessfulTime,
                    ),
                )
            }
        }
    };
}

/// The names of the C functions [`crate::export_fmi3!`] defines.
pub const EXPORTED: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3EnterContinuousTimeMode",
    "fmi3EvaluateDiscreteStates",
    "fmi3EnterStepMode",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    "fmi3GetInt32",
    "fmi3SetInt32",
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    "fmi3GetFloat32",
    "fmi3SetFloat32",
    "fmi3GetInt8",
    "fmi3SetInt8",
    "fmi3GetUInt8",
    "fmi3SetUInt8",
    "fmi3GetInt16",
    "fmi3SetInt16",
    "fmi3GetUInt16",
    "fmi3SetUInt16",
    "fmi3GetUInt32",
    "fmi3SetUInt32",
    "fmi3GetInt64",
    "fmi3SetInt64",
    "fmi3GetString",
    "fmi3SetString",
    "fmi3GetBinary",
    "fmi3SetBinary",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3ActivateModelPartition",
    "fmi3UpdateDiscreteStates",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
];
