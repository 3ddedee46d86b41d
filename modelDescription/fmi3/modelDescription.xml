<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="QuadLegController" instantiationToken="{e18ad29a-d713-5357-94c8-66caf32d9c5b}" description="SMC, TJ and ATJ trajectory tracking for a 3-DOF quadruped leg (Shojaei, Rahmanei and Sadati), with an optional embedded RK4 plant" version="0.1.0" generationTool="quadleg 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="QuadLegController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m3">
      <BaseUnit kg="1" m="-2" s="-2"/>
    </Unit>
    <Unit name="N.s3/m3">
      <BaseUnit kg="1" m="-2" s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Controller" description="The trajectory-tracking controller">
      <Item name="SMC" value="1" description="sliding mode control in joint space (paper eqs. 3-11)"/>
      <Item name="TJ" value="2" description="transpose Jacobian (paper eq. 12)"/>
      <Item name="ATJ" value="3" description="adaptive transpose Jacobian (paper eqs. 16-25)"/>
    </EnumerationType>
    <EnumerationType name="PlantMode" description="Where the leg's plant runs">
      <Item name="embedded" value="1" description="inside the FMU: the paper's closed loop, no inputs needed"/>
      <Item name="external" value="2" description="outside: the FMU is a pure controller from q_meas, qd_meas to tau"/>
      <Item name="shm" value="3" description="in a quadleg-plant process or a hardware driver, in lock-step over iceoryx2 shared memory"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: bad arguments, illegal call sequences, failed steps. Always logged."/>
    <Category name="logStatusWarning" description="Warnings and discards. Always logged."/>
    <Category name="logCalls" description="Every FMI call, when debug logging is on."/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Enumeration name="controller" valueReference="1" description="The controller" causality="parameter" variability="fixed" initial="exact" declaredType="Controller" start="3"/>
    <Enumeration name="plant" valueReference="2" description="Where the plant runs" causality="parameter" variability="fixed" initial="exact" declaredType="PlantMode" start="1"/>
    <Float64 name="control_period" valueReference="3" description="Control period T: the controller runs every T with zero-order hold" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0.00001" max="1" start="0.001"/>
    <Int32 name="plant_substeps" valueReference="4" description="RK4 substeps of the embedded plant per control period" causality="parameter" variability="fixed" initial="exact" min="1" max="100" start="10"/>
    <Float64 name="mass_uncertainty" valueReference="5" description="Mass uncertainty u: the embedded plant's masses and inertias are nominal x (1 + u); SMC keeps the nominal model" causality="parameter" variability="fixed" initial="exact" unit="1" displayUnit="%" min="-1" start="0"/>
    <Float64 name="deviation" valueReference="6" description="Initial foot deviation from the path start, p(0) = p_start + deviation" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.02 0.004 -0.012">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="gravity" valueReference="7" description="Gravitational acceleration in the base frame (x points up)" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="-9.81 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.mass" valueReference="8" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), per link" causality="parameter" variability="fixed" initial="exact" unit="kg" displayUnit="g" min="0" start="0.1 0.3 0.15">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.length" valueReference="9" description="Length of the link, per link" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.12 0.36 0.36">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.com" valueReference="10" description="Distance from the link's joint to its centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.06 0.18 0.175">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.inertia" valueReference="11" description="Transverse inertia of the link about its centre of mass (nominal), per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" start="0.00012 0.00324 0.00162">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path.start" valueReference="12" description="Desired foot position at t = 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="-0.65 0.12 -0.1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path.lift_direction" valueReference="13" description="Direction of the step height (normalised; not the zero vector)" causality="parameter" variability="fixed" initial="exact" unit="1" start="1 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path.step_direction" valueReference="14" description="Direction of the step length (normalised; not the zero vector)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0 0 1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path.step_length" valueReference="15" description="Step length S of the semi-ellipse" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.2"/>
    <Float64 name="path.step_height" valueReference="16" description="Step height H of the semi-ellipse" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.1"/>
    <Float64 name="path.accel_time" valueReference="17" description="Acceleration time t_a of the trapezoidal time law (eq. 28); at most half the duration" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0.5"/>
    <Float64 name="path.acceleration" valueReference="18" description="Acceleration a of the trapezoidal time law (eq. 28)" causality="parameter" variability="fixed" initial="exact" unit="m/s2" min="0" start="0.1"/>
    <Float64 name="path.duration" valueReference="19" description="Duration t_f of the step: a whole number of control periods, at most 4,000,000 of them" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="3600" start="3"/>
    <Float64 name="tj.Kp" valueReference="20" description="TJ proportional gain K_p" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="700 700 700">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tj.Kd" valueReference="21" description="TJ derivative gain K_d" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="7 7 7">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="atj.Gamma_PP" valueReference="22" description="ATJ proportional adaptation rate Gamma_PP (eq. 19)" causality="parameter" variability="fixed" initial="exact" unit="N/m3" min="0" start="20000 20000 40000">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="atj.Gamma_PI" valueReference="23" description="ATJ integral adaptation rate Gamma_PI (eqs. 20, 24)" causality="parameter" variability="fixed" initial="exact" unit="N/m3" min="0" start="20000 20000 40000">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="atj.Gamma_dP" valueReference="24" description="ATJ proportional adaptation rate Gamma_dP (eq. 21)" causality="parameter" variability="fixed" initial="exact" unit="N.s3/m3" min="0" start="300 3000 200">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="atj.Gamma_dI" valueReference="25" description="ATJ integral adaptation rate Gamma_dI (eq. 22)" causality="parameter" variability="fixed" initial="exact" unit="N.s3/m3" min="0" start="300 3000 200">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="atj.delta_P" valueReference="26" description="ATJ leakage delta_P of K_PI (eq. 20)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.04"/>
    <Float64 name="atj.delta_d" valueReference="27" description="ATJ leakage delta_d of K_dI (eq. 22)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="0.04"/>
    <Float64 name="atj.Kp_init" valueReference="28" description="ATJ initial K_PI" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="700 700 700">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="atj.Kd_init" valueReference="29" description="ATJ initial K_dI" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="7 7 7">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="atj.omega_n" valueReference="30" description="Natural frequency of ATJ's reference model (eq. 25)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0" start="100"/>
    <Float64 name="atj.zeta" valueReference="31" description="Damping ratio of ATJ's reference model (eq. 25)" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.9"/>
    <Float64 name="smc.lambda" valueReference="32" description="SMC sliding-surface slope lambda" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" start="10 10 10">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="smc.eta" valueReference="33" description="SMC reaching rate eta" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" min="0" start="10 10 10">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="smc.F_un" valueReference="34" description="SMC uncertainty bound F_un; the switching gain is K = eta + F_un" causality="parameter" variability="fixed" initial="exact" unit="rad/s2" min="0" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="smc.Phi" valueReference="35" description="SMC boundary layer Phi of tanh(s / Phi)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0" start="0.05"/>
    <Float64 name="q_meas" valueReference="36" description="Measured angle of each joint (used when plant = external)" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd_meas" valueReference="37" description="Measured angular velocity of each joint (used when plant = external)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau" valueReference="38" description="Torque the controller computed at the start of the step just completed (with io_delay = 1 the plant holds it over the next period)" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="39" description="Angle at the current communication point" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="40" description="Angular velocity at the current communication point" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p" valueReference="41" description="Foot position FK(q)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p_d" valueReference="42" description="Desired foot position on the path" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e" valueReference="43" description="Tracking error p_d - p" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rmse" valueReference="44" description="Root mean square of e since t = 0 (eq. 26, trapezoid)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rmse_norm" valueReference="45" description="Euclidean norm of the three RMSE components" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="energy" valueReference="46" description="Control energy since t = 0: sum of |tau' dq| per period (eq. 27)" causality="output" variability="continuous" initial="calculated" unit="J"/>
    <Float64 name="Kp" valueReference="47" description="Proportional gain used for tau (ATJ adapts it; zero for SMC)" causality="output" variability="continuous" initial="calculated" unit="N/m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Kd" valueReference="48" description="Derivative gain used for tau (ATJ adapts it; zero for SMC)" causality="output" variability="continuous" initial="calculated" unit="N.s/m">
      <Dimension start="3"/>
    </Float64>
    <String name="leg" valueReference="49" description="The leg whose iceoryx2 services to use: quadleg/&lt;leg&gt;/plant/* and quadleg/&lt;leg&gt;/telemetry" causality="parameter" variability="fixed" initial="exact">
      <Start value="leg0"/>
    </String>
    <Boolean name="telemetry" valueReference="50" description="Publish a telemetry sample every tick on quadleg/&lt;leg&gt;/telemetry (always on when plant = shm)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="shm_timeout" valueReference="51" description="How long a step waits for the plant process before it fails (plant = shm)" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" max="60" start="1"/>
    <Float64 name="shm_spin" valueReference="52" description="How long a step busy-spins for the plant's answer before it blocks (plant = shm)" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" max="1" start="0.0002"/>
    <Int32 name="max_step_ticks" valueReference="53" description="The most control periods one doStep may take; a longer step is an error, so every call returns in bounded time" causality="parameter" variability="fixed" initial="exact" min="1" max="1000000" start="100000"/>
    <Int32 name="telemetry_failures" valueReference="54" description="Telemetry samples that could not be published since instantiation (the first failure is also logged as a warning)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="io_delay" valueReference="55" description="Torque delay in control periods: 0 holds tau_k over [t_k, t_k+1]; 1 holds tau_k-1 there (zero over the first period), as a computation delay or a Jacobi co-simulation master does" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="overshoot" valueReference="56" description="Overshoot since t = 0: how far the foot passed the path on the side opposite its initial error, zero when it did not (docs/model.md §6)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="peak_torque" valueReference="57" description="Largest |tau| applied since t = 0" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="38"/>
    <Output valueReference="39"/>
    <Output valueReference="40"/>
    <Output valueReference="41"/>
    <Output valueReference="42"/>
    <Output valueReference="43"/>
    <Output valueReference="44"/>
    <Output valueReference="45"/>
    <Output valueReference="46"/>
    <Output valueReference="47"/>
    <Output valueReference="48"/>
    <Output valueReference="54"/>
    <Output valueReference="56"/>
    <Output valueReference="57"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
  </ModelStructure>
</fmiModelDescription>
