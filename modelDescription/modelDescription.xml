<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BatWing" guid="{7c0284a6-c956-98d2-ab00-2482609b03ef}" description="Bat-scale flapping-wing robot with wing twist and fold: two prescribed wings (flap, pitch, linear twist, handwing fold), quasi-steady blade elements, free longitudinal body (or clamped in a wind tunnel)" author="BatWing" version="0.1.0" generationTool="batwing-fmu 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="BatWing" completedIntegratorStepNotNeeded="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="BatWing" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State changes of the instance, the trim result, saved and restored states"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard (a diverged step)"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error, with the reason"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (a caught panic)"/>
    <Category name="logCalls" description="Every FMI call as it is made"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="frequency" valueReference="0" description="Flapping frequency f; the wingbeat phase integrates ψ' = 2πf" causality="input" variability="continuous">
      <Real unit="Hz" min="0.0" max="100.0" start="8.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="pitch_phase" valueReference="1" description="Pitch phase Θp in θr = −Θr sin(ψ + Θp) + Θo" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="pitch_offset" valueReference="2" description="Pitch offset Θo of the root pitch" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0.1"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="twist_ratio" valueReference="3" description="Twist ratio ξ = tip/root pitch (1 = flat wing)" causality="input" variability="continuous">
      <Real min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="fold_amplitude" valueReference="4" description="Fold amplitude Σ: σ = ½Σ(1 − sin ψ)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.0" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="gust_vx" valueReference="5" description="Gust: velocity of the air along X in G; the blade elements and the body drag see the air relative to it" causality="input" variability="continuous">
      <Real unit="m/s" min="-40.0" max="40.0" start="0.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="gust_vz" valueReference="6" description="Gust: velocity of the air along Z (up) in G" causality="input" variability="continuous">
      <Real unit="m/s" min="-40.0" max="40.0" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="external_force_x" valueReference="7" description="External force on the body centre of mass along X in G" causality="input" variability="continuous">
      <Real unit="N" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="external_force_z" valueReference="8" description="External force on the body centre of mass along Z (up) in G" causality="input" variability="continuous">
      <Real unit="N" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="external_pitch_moment" valueReference="9" description="External pitch moment on the body, nose-up positive" causality="input" variability="continuous">
      <Real unit="N.m" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="x" valueReference="10" description="Body forward position X_b (global frame G)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="z" valueReference="11" description="Body height Z_b (up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="pitch" valueReference="12" description="Body pitch θ_b, nose-up positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="vx" valueReference="13" description="Body forward velocity dX_b/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="11"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="vz" valueReference="14" description="Body vertical velocity dZ_b/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="12"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="pitch_rate" valueReference="15" description="Body pitch rate dθ_b/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="13"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="lift" valueReference="16" description="Total aerodynamic Z force of both wings / weight m g" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="thrust" valueReference="17" description="Total aerodynamic X force of both wings / weight m g" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="lift_quarter" valueReference="18" description="Z force of the segment at 1/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="thrust_quarter" valueReference="19" description="X force of the segment at 1/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="aoa_quarter" valueReference="20" description="Effective angle of attack of the segment at 1/4 semispan" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="lift_three_quarter" valueReference="21" description="Z force of the segment at 3/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="thrust_three_quarter" valueReference="22" description="X force of the segment at 3/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="aoa_three_quarter" valueReference="23" description="Effective angle of attack of the segment at 3/4 semispan" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="flap_angle" valueReference="24" description="Root flapping angle φr = −Φr cos ψ (positive = wing down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="pitch_angle" valueReference="25" description="Root pitch angle θr (positive = leading edge up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="fold_angle" valueReference="26" description="Handwing fold angle σ relative to the armwing" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="joint_torque" valueReference="27" description="Flapping joint torque τφ of both wings" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="power" valueReference="28" description="Instantaneous wing power P_tot = τ·q'" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="mean_positive_power" valueReference="29" description="Mean of P+ = max(P_tot, 0) over the last complete wingbeat (0 before the first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="cost_of_transport" valueReference="30" description="COT = mean P+ / (m g U) over the last complete wingbeat, U its mean forward speed (0 before the first or if U ≤ 0)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="fold_power" valueReference="31" description="Power the fold hinges would need (not part of P_tot)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="wingbeat_phase" valueReference="32" description="Wingbeat phase ψ wrapped to [0, 2π), 0 at the top of the stroke (the state phase, wrapped)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="phase" valueReference="33" description="Wingbeat phase ψ (integrated, ψ' = 2πf)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="positive_work" valueReference="34" description="Running integral of P+ = max(P_tot, 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="ax" valueReference="35" description="Body forward acceleration" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="14"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="az" valueReference="36" description="Body vertical acceleration" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="15"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="pitch_accel" valueReference="37" description="Body pitch acceleration" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="16"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="phase_rate" valueReference="38" description="Wingbeat phase rate ψ' = 2πf" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="34"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="positive_power" valueReference="39" description="P+ = max(P_tot, 0)" causality="local" variability="continuous" initial="calculated">
      <Real unit="W" derivative="35"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="total_mass" valueReference="40" description="Total mass m (body and both wings)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0001" start="0.034"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="wing_mass" valueReference="41" description="Mass of both wings m_w, carried by the armwing" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-6" start="0.006"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="body_pitch_inertia" valueReference="42" description="Body pitch inertia I_b about the body centre of mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-10" start="6e-6"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="span" valueReference="43" description="Wing span b, tip to tip" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" start="0.36"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="aspect_ratio" valueReference="44" description="Aspect ratio AR (chord c = b/AR)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.1" start="6.0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="segments" valueReference="45" description="Blade elements per wing N (even, 2…64)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="64" start="10"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="flap_amplitude" valueReference="46" description="Root flapping amplitude Φr" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.001" max="1.5533430342749532" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="pitch_amplitude" valueReference="47" description="Root pitching amplitude Θr" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5533430342749532" start="0.2617993877991494"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="shoulder_x" valueReference="48" description="Shoulder (wing root) position in the body frame, x towards the head" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="shoulder_z" valueReference="49" description="Shoulder position in the body frame, z dorsal" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="air_density" valueReference="50" description="Air density ρ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.001" start="1.225"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="gravity" valueReference="51" description="Gravitational acceleration g (along −Z)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.001" start="9.81"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="lift_coefficient" valueReference="52" description="k_l in C_l = k_l sin 2α" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.6"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="drag_coefficient_0" valueReference="53" description="d0 in C_d = d0 − d2 cos 2α" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.135"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="drag_coefficient_2" valueReference="54" description="d2 in C_d = d0 − d2 cos 2α" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.05"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="body_drag_area" valueReference="55" description="Body parasite drag area C_D S" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="steps_per_wingbeat" valueReference="56" description="RK4 steps per wingbeat used by the trim" causality="parameter" variability="fixed" initial="exact">
      <Integer min="8" max="2000" start="120"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="shooting_intervals" valueReference="57" description="Multiple-shooting intervals per wingbeat in the trim (divides steps_per_wingbeat)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="64" start="4"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="x0" valueReference="58" description="Initial X_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="z0" valueReference="59" description="Initial Z_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="pitch0" valueReference="60" description="Initial body pitch θ_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="vx0" valueReference="61" description="Initial forward velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="5.0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="vz0" valueReference="62" description="Initial vertical velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="pitch_rate0" valueReference="63" description="Initial body pitch rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="phase0" valueReference="64" description="Initial wingbeat phase ψ (0 = top of the stroke)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="step_size" valueReference="65" description="Largest internal RK4 sub-step of a co-simulation step (a DoStep may take at most MAX_SUBSTEPS = 100000 of them)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-7" max="0.1" start="0.001"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="body_mode" valueReference="66" description="Body mode: 0 = free flight, 1 = clamped on a balance in a wind tunnel" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="wind_speed" valueReference="67" description="Clamped mode: wind speed U (the body moves at U through still air)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="40.0" start="5.0"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="mount_pitch" valueReference="68" description="Clamped mode: body pitch on the mount" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="start_on_trim" valueReference="69" description="At initialisation, trim level flight (minimum frequency) and start on the periodic orbit; the trimmed f, Θp, Θo, ξ, Σ replace the inputs" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="trim_speed" valueReference="70" description="Trim: mean forward speed U_x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.1" max="40.0" start="5.0"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="trim_twist" valueReference="71" description="Trim: twist ratio ξ" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="trim_fold" valueReference="72" description="Trim: fold amplitude Σ" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="3.141592653589793" start="0.7853981633974483"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies="11" dependenciesKind="constant"/>
      <Unknown index="12" dependencies="12" dependenciesKind="constant"/>
      <Unknown index="13" dependencies="13" dependenciesKind="constant"/>
      <Unknown index="14" dependencies="14" dependenciesKind="constant"/>
      <Unknown index="15" dependencies="15" dependenciesKind="constant"/>
      <Unknown index="16" dependencies="16" dependenciesKind="constant"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="1 2 3 4 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="1 2 3 4 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="1 2 3 4 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="34" dependenciesKind="dependent"/>
      <Unknown index="26" dependencies="2 3 34" dependenciesKind="dependent constant dependent"/>
      <Unknown index="27" dependencies="5 34" dependenciesKind="dependent dependent"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="34 35" dependenciesKind="dependent dependent"/>
      <Unknown index="31" dependencies="11 34 35" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="34" dependenciesKind="dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="14" dependencies="14" dependenciesKind="constant"/>
      <Unknown index="15" dependencies="15" dependenciesKind="constant"/>
      <Unknown index="16" dependencies="16" dependenciesKind="constant"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="1" dependenciesKind="constant"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 13 14 15 16 34" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="11" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="12" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="13" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="14" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="15" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="16" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="19" dependencies="1 2 3 4 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="20" dependencies="1 2 3 4 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="21" dependencies="1 2 3 4 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="25" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="26" dependencies="2 3 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="27" dependencies="5 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="30" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="31" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="33" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="34" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="35" dependencies="41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="39" dependencies="1 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
