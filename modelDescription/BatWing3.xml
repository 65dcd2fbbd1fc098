<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BatWing3" instantiationToken="{9e17733c-99e3-6aba-41e4-71aa697da65e}" description="Bat-scale flapping-wing robot with wing twist and fold: two prescribed wings (flap, pitch, linear twist, handwing fold), quasi-steady blade elements, free longitudinal body (or clamped in a wind tunnel)" author="BatWing" version="0.1.0" generationTool="batwing-fmu 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="BatWing3" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="true"/>
  <CoSimulation modelIdentifier="BatWing3" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
  <TypeDefinitions>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="Hz" unit="Hz"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="W" unit="W"/>
    <Float64Type name="J" unit="J"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="m2" unit="m2"/>
  </TypeDefinitions>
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
    <Float64 name="frequency" valueReference="0" description="Flapping frequency f; the wingbeat phase integrates ψ' = 2πf" causality="input" variability="continuous" declaredType="Hz" min="0.0" max="100.0" start="8.0"/>
    <Float64 name="pitch_phase" valueReference="1" description="Pitch phase Θp in θr = −Θr sin(ψ + Θp) + Θo" causality="input" variability="continuous" declaredType="rad" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    <Float64 name="pitch_offset" valueReference="2" description="Pitch offset Θo of the root pitch" causality="input" variability="continuous" declaredType="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.1"/>
    <Float64 name="twist_ratio" valueReference="3" description="Twist ratio ξ = tip/root pitch (1 = flat wing)" causality="input" variability="continuous" min="0.0" max="10.0" start="1.0"/>
    <Float64 name="fold_amplitude" valueReference="4" description="Fold amplitude Σ: σ = ½Σ(1 − sin ψ)" causality="input" variability="continuous" declaredType="rad" min="0.0" max="3.141592653589793" start="0.0"/>
    <Float64 name="gust_vx" valueReference="5" description="Gust: velocity of the air along X in G; the blade elements and the body drag see the air relative to it" causality="input" variability="continuous" declaredType="m/s" min="-40.0" max="40.0" start="0.0"/>
    <Float64 name="gust_vz" valueReference="6" description="Gust: velocity of the air along Z (up) in G" causality="input" variability="continuous" declaredType="m/s" min="-40.0" max="40.0" start="0.0"/>
    <Float64 name="external_force_x" valueReference="7" description="External force on the body centre of mass along X in G" causality="input" variability="continuous" declaredType="N" min="-100.0" max="100.0" start="0.0"/>
    <Float64 name="external_force_z" valueReference="8" description="External force on the body centre of mass along Z (up) in G" causality="input" variability="continuous" declaredType="N" min="-100.0" max="100.0" start="0.0"/>
    <Float64 name="external_pitch_moment" valueReference="9" description="External pitch moment on the body, nose-up positive" causality="input" variability="continuous" declaredType="N.m" min="-10.0" max="10.0" start="0.0"/>
    <Float64 name="x" valueReference="10" description="Body forward position X_b (global frame G)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="z" valueReference="11" description="Body height Z_b (up)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="pitch" valueReference="12" description="Body pitch θ_b, nose-up positive" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="vx" valueReference="13" description="Body forward velocity dX_b/dt" causality="output" variability="continuous" initial="calculated" declaredType="m/s" derivative="10"/>
    <Float64 name="vz" valueReference="14" description="Body vertical velocity dZ_b/dt" causality="output" variability="continuous" initial="calculated" declaredType="m/s" derivative="11"/>
    <Float64 name="pitch_rate" valueReference="15" description="Body pitch rate dθ_b/dt" causality="output" variability="continuous" initial="calculated" declaredType="rad/s" derivative="12"/>
    <Float64 name="lift" valueReference="16" description="Total aerodynamic Z force of both wings / weight m g" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="thrust" valueReference="17" description="Total aerodynamic X force of both wings / weight m g" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="lift_quarter" valueReference="18" description="Z force of the segment at 1/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="thrust_quarter" valueReference="19" description="X force of the segment at 1/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="aoa_quarter" valueReference="20" description="Effective angle of attack of the segment at 1/4 semispan" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="lift_three_quarter" valueReference="21" description="Z force of the segment at 3/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="thrust_three_quarter" valueReference="22" description="X force of the segment at 3/4 semispan (one segment, one wing) / weight" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="aoa_three_quarter" valueReference="23" description="Effective angle of attack of the segment at 3/4 semispan" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="flap_angle" valueReference="24" description="Root flapping angle φr = −Φr cos ψ (positive = wing down)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="pitch_angle" valueReference="25" description="Root pitch angle θr (positive = leading edge up)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="fold_angle" valueReference="26" description="Handwing fold angle σ relative to the armwing" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="joint_torque" valueReference="27" description="Flapping joint torque τφ of both wings" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="power" valueReference="28" description="Instantaneous wing power P_tot = τ·q'" causality="output" variability="continuous" initial="calculated" declaredType="W"/>
    <Float64 name="mean_positive_power" valueReference="29" description="Mean of P+ = max(P_tot, 0) over the last complete wingbeat (0 before the first)" causality="output" variability="continuous" initial="calculated" declaredType="W"/>
    <Float64 name="cost_of_transport" valueReference="30" description="COT = mean P+ / (m g U) over the last complete wingbeat, U its mean forward speed (0 before the first or if U ≤ 0)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="fold_power" valueReference="31" description="Power the fold hinges would need (not part of P_tot)" causality="output" variability="continuous" initial="calculated" declaredType="W"/>
    <Float64 name="wingbeat_phase" valueReference="32" description="Wingbeat phase ψ wrapped to [0, 2π), 0 at the top of the stroke (the state phase, wrapped)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="phase" valueReference="33" description="Wingbeat phase ψ (integrated, ψ' = 2πf)" causality="local" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="positive_work" valueReference="34" description="Running integral of P+ = max(P_tot, 0)" causality="local" variability="continuous" initial="calculated" declaredType="J"/>
    <Float64 name="ax" valueReference="35" description="Body forward acceleration" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="13"/>
    <Float64 name="az" valueReference="36" description="Body vertical acceleration" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="14"/>
    <Float64 name="pitch_accel" valueReference="37" description="Body pitch acceleration" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="15"/>
    <Float64 name="phase_rate" valueReference="38" description="Wingbeat phase rate ψ' = 2πf" causality="local" variability="continuous" initial="calculated" declaredType="rad/s" derivative="33"/>
    <Float64 name="positive_power" valueReference="39" description="P+ = max(P_tot, 0)" causality="local" variability="continuous" initial="calculated" declaredType="W" derivative="34"/>
    <Float64 name="total_mass" valueReference="40" description="Total mass m (body and both wings)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.0001" start="0.034"/>
    <Float64 name="wing_mass" valueReference="41" description="Mass of both wings m_w, carried by the armwing" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="1e-6" start="0.006"/>
    <Float64 name="body_pitch_inertia" valueReference="42" description="Body pitch inertia I_b about the body centre of mass" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="1e-10" start="6e-6"/>
    <Float64 name="span" valueReference="43" description="Wing span b, tip to tip" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.001" start="0.36"/>
    <Float64 name="aspect_ratio" valueReference="44" description="Aspect ratio AR (chord c = b/AR)" causality="parameter" variability="fixed" initial="exact" min="0.1" start="6.0"/>
    <UInt64 name="segments" valueReference="45" description="Blade elements per wing N (even, 2…64)" causality="structuralParameter" variability="fixed" initial="exact" min="2" max="64" start="10"/>
    <Float64 name="flap_amplitude" valueReference="46" description="Root flapping amplitude Φr" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="0.001" max="1.5533430342749532" start="0.7853981633974483"/>
    <Float64 name="pitch_amplitude" valueReference="47" description="Root pitching amplitude Θr" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="0.0" max="1.5533430342749532" start="0.2617993877991494"/>
    <Float64 name="shoulder_x" valueReference="48" description="Shoulder (wing root) position in the body frame, x towards the head" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="shoulder_z" valueReference="49" description="Shoulder position in the body frame, z dorsal" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="air_density" valueReference="50" description="Air density ρ" causality="parameter" variability="fixed" initial="exact" declaredType="kg/m3" min="0.001" start="1.225"/>
    <Float64 name="gravity" valueReference="51" description="Gravitational acceleration g (along −Z)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="0.001" start="9.81"/>
    <Float64 name="lift_coefficient" valueReference="52" description="k_l in C_l = k_l sin 2α" causality="parameter" variability="fixed" initial="exact" min="0.0" start="1.6"/>
    <Float64 name="drag_coefficient_0" valueReference="53" description="d0 in C_d = d0 − d2 cos 2α" causality="parameter" variability="fixed" initial="exact" min="0.0" start="1.135"/>
    <Float64 name="drag_coefficient_2" valueReference="54" description="d2 in C_d = d0 − d2 cos 2α" causality="parameter" variability="fixed" initial="exact" min="0.0" start="1.05"/>
    <Float64 name="body_drag_area" valueReference="55" description="Body parasite drag area C_D S" causality="parameter" variability="fixed" initial="exact" declaredType="m2" min="0.0" start="0.0"/>
    <Int32 name="steps_per_wingbeat" valueReference="56" description="RK4 steps per wingbeat used by the trim" causality="parameter" variability="fixed" initial="exact" min="8" max="2000" start="120"/>
    <Int32 name="shooting_intervals" valueReference="57" description="Multiple-shooting intervals per wingbeat in the trim (divides steps_per_wingbeat)" causality="parameter" variability="fixed" initial="exact" min="2" max="64" start="4"/>
    <Float64 name="x0" valueReference="58" description="Initial X_b" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="z0" valueReference="59" description="Initial Z_b" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="pitch0" valueReference="60" description="Initial body pitch θ_b" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="vx0" valueReference="61" description="Initial forward velocity" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="5.0"/>
    <Float64 name="vz0" valueReference="62" description="Initial vertical velocity" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="pitch_rate0" valueReference="63" description="Initial body pitch rate" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="phase0" valueReference="64" description="Initial wingbeat phase ψ (0 = top of the stroke)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    <Float64 name="step_size" valueReference="65" description="Largest internal RK4 sub-step of a co-simulation step (a DoStep may take at most MAX_SUBSTEPS = 100000 of them)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="1e-7" max="0.1" start="0.001"/>
    <Int32 name="body_mode" valueReference="66" description="Body mode: 0 = free flight, 1 = clamped on a balance in a wind tunnel" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="wind_speed" valueReference="67" description="Clamped mode: wind speed U (the body moves at U through still air)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="0.0" max="40.0" start="5.0"/>
    <Float64 name="mount_pitch" valueReference="68" description="Clamped mode: body pitch on the mount" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    <Boolean name="start_on_trim" valueReference="69" description="At initialisation, trim level flight (minimum frequency) and start on the periodic orbit; the trimmed f, Θp, Θo, ξ, Σ replace the inputs" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="trim_speed" valueReference="70" description="Trim: mean forward speed U_x" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="0.1" max="40.0" start="5.0"/>
    <Float64 name="trim_twist" valueReference="71" description="Trim: twist ratio ξ" causality="parameter" variability="fixed" initial="exact" min="0.0" max="10.0" start="1.0"/>
    <Float64 name="trim_fold" valueReference="72" description="Trim: fold amplitude Σ" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="0.0" max="3.141592653589793" start="0.7853981633974483"/>
    <Float64 name="segment_lift" valueReference="73" description="Z force of each blade element of one wing, root to tip / weight m g" causality="output" variability="continuous" initial="calculated">
      <Dimension valueReference="45"/>
    </Float64>
    <Float64 name="segment_thrust" valueReference="74" description="X force of each blade element of one wing, root to tip / weight m g" causality="output" variability="continuous" initial="calculated">
      <Dimension valueReference="45"/>
    </Float64>
    <Float64 name="segment_aoa" valueReference="75" description="Effective angle of attack of each blade element of one wing, root to tip" causality="output" variability="continuous" initial="calculated" declaredType="rad">
      <Dimension valueReference="45"/>
    </Float64>
    <Float64 name="segment_station" valueReference="76" description="Spanwise station r_i = (i − 1/2) R/N of each blade element from the wing root" causality="output" variability="continuous" initial="calculated" declaredType="m">
      <Dimension valueReference="45"/>
    </Float64>
    <Float64 name="time" valueReference="77" description="Simulated time" causality="independent" variability="continuous" declaredType="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="10" dependenciesKind="constant"/>
    <Output valueReference="11" dependencies="11" dependenciesKind="constant"/>
    <Output valueReference="12" dependencies="12" dependenciesKind="constant"/>
    <Output valueReference="13" dependencies="13" dependenciesKind="constant"/>
    <Output valueReference="14" dependencies="14" dependenciesKind="constant"/>
    <Output valueReference="15" dependencies="15" dependenciesKind="constant"/>
    <Output valueReference="16" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="17" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="18" dependencies="0 1 2 3 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="19" dependencies="0 1 2 3 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="20" dependencies="0 1 2 3 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="21" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="22" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="23" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="24" dependencies="33" dependenciesKind="dependent"/>
    <Output valueReference="25" dependencies="1 2 33" dependenciesKind="dependent constant dependent"/>
    <Output valueReference="26" dependencies="4 33" dependenciesKind="dependent dependent"/>
    <Output valueReference="27" dependencies="0 1 2 3 4 5 6 7 8 9 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="28" dependencies="0 1 2 3 4 5 6 7 8 9 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="29" dependencies="33 34" dependenciesKind="dependent dependent"/>
    <Output valueReference="30" dependencies="10 33 34" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="31" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="32" dependencies="33" dependenciesKind="dependent"/>
    <Output valueReference="73" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="74" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="75" dependencies="0 1 2 3 4 5 6 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="76" dependencies=""/>
    <ContinuousStateDerivative valueReference="13" dependencies="13" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="14" dependencies="14" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="15" dependencies="15" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="35" dependencies="0 1 2 3 4 5 6 7 8 9 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="36" dependencies="0 1 2 3 4 5 6 7 8 9 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="37" dependencies="0 1 2 3 4 5 6 7 8 9 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="38" dependencies="0" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 12 13 14 15 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="11" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="12" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="13" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="14" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="15" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="16" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="17" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="18" dependencies="0 1 2 3 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="19" dependencies="0 1 2 3 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="20" dependencies="0 1 2 3 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="21" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="22" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="23" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="24" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="25" dependencies="1 2 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="26" dependencies="4 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="27" dependencies="0 1 2 3 4 5 6 7 8 9 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="28" dependencies="0 1 2 3 4 5 6 7 8 9 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="29" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="30" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="31" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="32" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="33" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="34" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="35" dependencies="0 1 2 3 4 5 6 7 8 9 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="36" dependencies="0 1 2 3 4 5 6 7 8 9 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="37" dependencies="0 1 2 3 4 5 6 7 8 9 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="38" dependencies="0 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="73" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="74" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="75" dependencies="0 1 2 3 4 5 6 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
    <InitialUnknown valueReference="76" dependencies="40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72"/>
  </ModelStructure>
</fmiModelDescription>
