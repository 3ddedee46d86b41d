<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuadLegController" guid="{f6aa5ede-3cb9-57ea-94af-85c156d85a09}" description="SMC, TJ and ATJ trajectory tracking for a 3-DOF quadruped leg (Shojaei, Rahmanei and Sadati), with an optional embedded RK4 plant" version="0.1.0" generationTool="quadleg 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="QuadLegController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="Controller" description="The trajectory-tracking controller">
      <Enumeration>
        <Item name="SMC" value="1" description="sliding mode control in joint space (paper eqs. 3-11)"/>
        <Item name="TJ" value="2" description="transpose Jacobian (paper eq. 12)"/>
        <Item name="ATJ" value="3" description="adaptive transpose Jacobian (paper eqs. 16-25)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="PlantMode" description="Where the leg's plant runs">
      <Enumeration>
        <Item name="embedded" value="1" description="inside the FMU: the paper's closed loop, no inputs needed"/>
        <Item name="external" value="2" description="outside: the FMU is a pure controller from q_meas, qd_meas to tau"/>
        <Item name="shm" value="3" description="in a quadleg-plant process or a hardware driver, in lock-step over iceoryx2 shared memory"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: bad arguments, illegal call sequences, failed steps. Always logged."/>
    <Category name="logStatusWarning" description="Warnings and discards. Always logged."/>
    <Category name="logCalls" description="Every FMI call, when debug logging is on."/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="controller" valueReference="1" causality="parameter" variability="fixed" initial="exact" description="The controller">
      <Enumeration declaredType="Controller" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="plant" valueReference="2" causality="parameter" variability="fixed" initial="exact" description="Where the plant runs">
      <Enumeration declaredType="PlantMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="control_period" valueReference="3" causality="parameter" variability="fixed" initial="exact" description="Control period T: the controller runs every T with zero-order hold">
      <Real unit="s" displayUnit="ms" min="0.00001" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="plant_substeps" valueReference="4" causality="parameter" variability="fixed" initial="exact" description="RK4 substeps of the embedded plant per control period">
      <Integer min="1" max="100" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="mass_uncertainty" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="Mass uncertainty u: the embedded plant's masses and inertias are nominal x (1 + u); SMC keeps the nominal model">
      <Real unit="1" displayUnit="%" min="-1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="deviation[1]" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Initial foot deviation from the path start, p(0) = p_start + deviation, x component">
      <Real unit="m" displayUnit="mm" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="deviation[2]" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Initial foot deviation from the path start, p(0) = p_start + deviation, y component">
      <Real unit="m" displayUnit="mm" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="deviation[3]" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Initial foot deviation from the path start, p(0) = p_start + deviation, z component">
      <Real unit="m" displayUnit="mm" start="-0.012"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[1]" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration in the base frame (x points up), x component">
      <Real unit="m/s2" start="-9.81"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[2]" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration in the base frame (x points up), y component">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[3]" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration in the base frame (x points up), z component">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="leg.mass[1]" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), link 1">
      <Real unit="kg" displayUnit="g" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="leg.mass[2]" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), link 2">
      <Real unit="kg" displayUnit="g" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="leg.mass[3]" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), link 3">
      <Real unit="kg" displayUnit="g" min="0" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="leg.length[1]" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Length of the link, link 1">
      <Real unit="m" displayUnit="mm" min="0" start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="leg.length[2]" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Length of the link, link 2">
      <Real unit="m" displayUnit="mm" min="0" start="0.36"/>
    </ScalarVariable>
    <ScalarVariable name="leg.length[3]" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Length of the link, link 3">
      <Real unit="m" displayUnit="mm" min="0" start="0.36"/>
    </ScalarVariable>
    <ScalarVariable name="leg.com[1]" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="Distance from the link's joint to its centre of mass, link 1">
      <Real unit="m" displayUnit="mm" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="leg.com[2]" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="Distance from the link's joint to its centre of mass, link 2">
      <Real unit="m" displayUnit="mm" min="0" start="0.18"/>
    </ScalarVariable>
    <ScalarVariable name="leg.com[3]" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="Distance from the link's joint to its centre of mass, link 3">
      <Real unit="m" displayUnit="mm" min="0" start="0.175"/>
    </ScalarVariable>
    <ScalarVariable name="leg.inertia[1]" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="Transverse inertia of the link about its centre of mass (nominal), link 1">
      <Real unit="kg.m2" min="0" start="0.00012"/>
    </ScalarVariable>
    <ScalarVariable name="leg.inertia[2]" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="Transverse inertia of the link about its centre of mass (nominal), link 2">
      <Real unit="kg.m2" min="0" start="0.00324"/>
    </ScalarVariable>
    <ScalarVariable name="leg.inertia[3]" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="Transverse inertia of the link about its centre of mass (nominal), link 3">
      <Real unit="kg.m2" min="0" start="0.00162"/>
    </ScalarVariable>
    <ScalarVariable name="path.start[1]" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="Desired foot position at t = 0, x component">
      <Real unit="m" displayUnit="mm" start="-0.65"/>
    </ScalarVariable>
    <ScalarVariable name="path.start[2]" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Desired foot position at t = 0, y component">
      <Real unit="m" displayUnit="mm" start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="path.start[3]" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Desired foot position at t = 0, z component">
      <Real unit="m" displayUnit="mm" start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="path.lift_direction[1]" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Direction of the step height (normalised; not the zero vector), x component">
      <Real unit="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="path.lift_direction[2]" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Direction of the step height (normalised; not the zero vector), y component">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="path.lift_direction[3]" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Direction of the step height (normalised; not the zero vector), z component">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="path.step_direction[1]" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Direction of the step length (normalised; not the zero vector), x component">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="path.step_direction[2]" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Direction of the step length (normalised; not the zero vector), y component">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="path.step_direction[3]" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Direction of the step length (normalised; not the zero vector), z component">
      <Real unit="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="path.step_length" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Step length S of the semi-ellipse">
      <Real unit="m" displayUnit="mm" min="0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="path.step_height" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="Step height H of the semi-ellipse">
      <Real unit="m" displayUnit="mm" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="path.accel_time" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Acceleration time t_a of the trapezoidal time law (eq. 28); at most half the duration">
      <Real unit="s" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="path.acceleration" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="Acceleration a of the trapezoidal time law (eq. 28)">
      <Real unit="m/s2" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="path.duration" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="Duration t_f of the step: a whole number of control periods, at most 4,000,000 of them">
      <Real unit="s" min="0" max="3600" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="tj.Kp[1]" valueReference="38" causality="parameter" variability="fixed" initial="exact" description="TJ proportional gain K_p, x component">
      <Real unit="N/m" min="0" start="700"/>
    </ScalarVariable>
    <ScalarVariable name="tj.Kp[2]" valueReference="39" causality="parameter" variability="fixed" initial="exact" description="TJ proportional gain K_p, y component">
      <Real unit="N/m" min="0" start="700"/>
    </ScalarVariable>
    <ScalarVariable name="tj.Kp[3]" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="TJ proportional gain K_p, z component">
      <Real unit="N/m" min="0" start="700"/>
    </ScalarVariable>
    <ScalarVariable name="tj.Kd[1]" valueReference="41" causality="parameter" variability="fixed" initial="exact" description="TJ derivative gain K_d, x component">
      <Real unit="N.s/m" min="0" start="7"/>
    </ScalarVariable>
    <ScalarVariable name="tj.Kd[2]" valueReference="42" causality="parameter" variability="fixed" initial="exact" description="TJ derivative gain K_d, y component">
      <Real unit="N.s/m" min="0" start="7"/>
    </ScalarVariable>
    <ScalarVariable name="tj.Kd[3]" valueReference="43" causality="parameter" variability="fixed" initial="exact" description="TJ derivative gain K_d, z component">
      <Real unit="N.s/m" min="0" start="7"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_PP[1]" valueReference="44" causality="parameter" variability="fixed" initial="exact" description="ATJ proportional adaptation rate Gamma_PP (eq. 19), x component">
      <Real unit="N/m3" min="0" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_PP[2]" valueReference="45" causality="parameter" variability="fixed" initial="exact" description="ATJ proportional adaptation rate Gamma_PP (eq. 19), y component">
      <Real unit="N/m3" min="0" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_PP[3]" valueReference="46" causality="parameter" variability="fixed" initial="exact" description="ATJ proportional adaptation rate Gamma_PP (eq. 19), z component">
      <Real unit="N/m3" min="0" start="40000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_PI[1]" valueReference="47" causality="parameter" variability="fixed" initial="exact" description="ATJ integral adaptation rate Gamma_PI (eqs. 20, 24), x component">
      <Real unit="N/m3" min="0" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_PI[2]" valueReference="48" causality="parameter" variability="fixed" initial="exact" description="ATJ integral adaptation rate Gamma_PI (eqs. 20, 24), y component">
      <Real unit="N/m3" min="0" start="20000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_PI[3]" valueReference="49" causality="parameter" variability="fixed" initial="exact" description="ATJ integral adaptation rate Gamma_PI (eqs. 20, 24), z component">
      <Real unit="N/m3" min="0" start="40000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_dP[1]" valueReference="50" causality="parameter" variability="fixed" initial="exact" description="ATJ proportional adaptation rate Gamma_dP (eq. 21), x component">
      <Real unit="N.s3/m3" min="0" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_dP[2]" valueReference="51" causality="parameter" variability="fixed" initial="exact" description="ATJ proportional adaptation rate Gamma_dP (eq. 21), y component">
      <Real unit="N.s3/m3" min="0" start="3000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_dP[3]" valueReference="52" causality="parameter" variability="fixed" initial="exact" description="ATJ proportional adaptation rate Gamma_dP (eq. 21), z component">
      <Real unit="N.s3/m3" min="0" start="200"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_dI[1]" valueReference="53" causality="parameter" variability="fixed" initial="exact" description="ATJ integral adaptation rate Gamma_dI (eq. 22), x component">
      <Real unit="N.s3/m3" min="0" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_dI[2]" valueReference="54" causality="parameter" variability="fixed" initial="exact" description="ATJ integral adaptation rate Gamma_dI (eq. 22), y component">
      <Real unit="N.s3/m3" min="0" start="3000"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Gamma_dI[3]" valueReference="55" causality="parameter" variability="fixed" initial="exact" description="ATJ integral adaptation rate Gamma_dI (eq. 22), z component">
      <Real unit="N.s3/m3" min="0" start="200"/>
    </ScalarVariable>
    <ScalarVariable name="atj.delta_P" valueReference="56" causality="parameter" variability="fixed" initial="exact" description="ATJ leakage delta_P of K_PI (eq. 20)">
      <Real unit="1/s" min="0" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="atj.delta_d" valueReference="57" causality="parameter" variability="fixed" initial="exact" description="ATJ leakage delta_d of K_dI (eq. 22)">
      <Real unit="1/s" min="0" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Kp_init[1]" valueReference="58" causality="parameter" variability="fixed" initial="exact" description="ATJ initial K_PI, x component">
      <Real unit="N/m" min="0" start="700"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Kp_init[2]" valueReference="59" causality="parameter" variability="fixed" initial="exact" description="ATJ initial K_PI, y component">
      <Real unit="N/m" min="0" start="700"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Kp_init[3]" valueReference="60" causality="parameter" variability="fixed" initial="exact" description="ATJ initial K_PI, z component">
      <Real unit="N/m" min="0" start="700"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Kd_init[1]" valueReference="61" causality="parameter" variability="fixed" initial="exact" description="ATJ initial K_dI, x component">
      <Real unit="N.s/m" min="0" start="7"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Kd_init[2]" valueReference="62" causality="parameter" variability="fixed" initial="exact" description="ATJ initial K_dI, y component">
      <Real unit="N.s/m" min="0" start="7"/>
    </ScalarVariable>
    <ScalarVariable name="atj.Kd_init[3]" valueReference="63" causality="parameter" variability="fixed" initial="exact" description="ATJ initial K_dI, z component">
      <Real unit="N.s/m" min="0" start="7"/>
    </ScalarVariable>
    <ScalarVariable name="atj.omega_n" valueReference="64" causality="parameter" variability="fixed" initial="exact" description="Natural frequency of ATJ's reference model (eq. 25)">
      <Real unit="rad/s" min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="atj.zeta" valueReference="65" causality="parameter" variability="fixed" initial="exact" description="Damping ratio of ATJ's reference model (eq. 25)">
      <Real unit="1" min="0" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="smc.lambda[1]" valueReference="66" causality="parameter" variability="fixed" initial="exact" description="SMC sliding-surface slope lambda, joint 1">
      <Real unit="1/s" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="smc.lambda[2]" valueReference="67" causality="parameter" variability="fixed" initial="exact" description="SMC sliding-surface slope lambda, joint 2">
      <Real unit="1/s" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="smc.lambda[3]" valueReference="68" causality="parameter" variability="fixed" initial="exact" description="SMC sliding-surface slope lambda, joint 3">
      <Real unit="1/s" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="smc.eta[1]" valueReference="69" causality="parameter" variability="fixed" initial="exact" description="SMC reaching rate eta, joint 1">
      <Real unit="rad/s2" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="smc.eta[2]" valueReference="70" causality="parameter" variability="fixed" initial="exact" description="SMC reaching rate eta, joint 2">
      <Real unit="rad/s2" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="smc.eta[3]" valueReference="71" causality="parameter" variability="fixed" initial="exact" description="SMC reaching rate eta, joint 3">
      <Real unit="rad/s2" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="smc.F_un[1]" valueReference="72" causality="parameter" variability="fixed" initial="exact" description="SMC uncertainty bound F_un; the switching gain is K = eta + F_un, joint 1">
      <Real unit="rad/s2" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="smc.F_un[2]" valueReference="73" causality="parameter" variability="fixed" initial="exact" description="SMC uncertainty bound F_un; the switching gain is K = eta + F_un, joint 2">
      <Real unit="rad/s2" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="smc.F_un[3]" valueReference="74" causality="parameter" variability="fixed" initial="exact" description="SMC uncertainty bound F_un; the switching gain is K = eta + F_un, joint 3">
      <Real unit="rad/s2" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="smc.Phi" valueReference="75" causality="parameter" variability="fixed" initial="exact" description="SMC boundary layer Phi of tanh(s / Phi)">
      <Real unit="rad/s" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[1]" valueReference="76" causality="input" variability="continuous" description="Measured angle of joint 1 (used when plant = external)">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[2]" valueReference="77" causality="input" variability="continuous" description="Measured angle of joint 2 (used when plant = external)">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_meas[3]" valueReference="78" causality="input" variability="continuous" description="Measured angle of joint 3 (used when plant = external)">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_meas[1]" valueReference="79" causality="input" variability="continuous" description="Measured angular velocity of joint 1 (used when plant = external)">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_meas[2]" valueReference="80" causality="input" variability="continuous" description="Measured angular velocity of joint 2 (used when plant = external)">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="qd_meas[3]" valueReference="81" causality="input" variability="continuous" description="Measured angular velocity of joint 3 (used when plant = external)">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="82" causality="output" variability="continuous" initial="calculated" description="Torque the controller computed at the start of the step just completed (with io_delay = 1 the plant holds it over the next period) of joint 1">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="83" causality="output" variability="continuous" initial="calculated" description="Torque the controller computed at the start of the step just completed (with io_delay = 1 the plant holds it over the next period) of joint 2">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="84" causality="output" variability="continuous" initial="calculated" description="Torque the controller computed at the start of the step just completed (with io_delay = 1 the plant holds it over the next period) of joint 3">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="85" causality="output" variability="continuous" initial="calculated" description="Angle at the current communication point of joint 1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="86" causality="output" variability="continuous" initial="calculated" description="Angle at the current communication point of joint 2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="87" causality="output" variability="continuous" initial="calculated" description="Angle at the current communication point of joint 3">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="qd[1]" valueReference="88" causality="output" variability="continuous" initial="calculated" description="Angular velocity at the current communication point of joint 1">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[2]" valueReference="89" causality="output" variability="continuous" initial="calculated" description="Angular velocity at the current communication point of joint 2">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[3]" valueReference="90" causality="output" variability="continuous" initial="calculated" description="Angular velocity at the current communication point of joint 3">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="91" causality="output" variability="continuous" initial="calculated" description="Foot position FK(q), x component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="92" causality="output" variability="continuous" initial="calculated" description="Foot position FK(q), y component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="93" causality="output" variability="continuous" initial="calculated" description="Foot position FK(q), z component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[1]" valueReference="94" causality="output" variability="continuous" initial="calculated" description="Desired foot position on the path, x component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[2]" valueReference="95" causality="output" variability="continuous" initial="calculated" description="Desired foot position on the path, y component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[3]" valueReference="96" causality="output" variability="continuous" initial="calculated" description="Desired foot position on the path, z component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="e[1]" valueReference="97" causality="output" variability="continuous" initial="calculated" description="Tracking error p_d - p, x component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="e[2]" valueReference="98" causality="output" variability="continuous" initial="calculated" description="Tracking error p_d - p, y component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="e[3]" valueReference="99" causality="output" variability="continuous" initial="calculated" description="Tracking error p_d - p, z component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="rmse[1]" valueReference="100" causality="output" variability="continuous" initial="calculated" description="Root mean square of e since t = 0 (eq. 26, trapezoid), x component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="rmse[2]" valueReference="101" causality="output" variability="continuous" initial="calculated" description="Root mean square of e since t = 0 (eq. 26, trapezoid), y component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="rmse[3]" valueReference="102" causality="output" variability="continuous" initial="calculated" description="Root mean square of e since t = 0 (eq. 26, trapezoid), z component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="rmse_norm" valueReference="103" causality="output" variability="continuous" initial="calculated" description="Euclidean norm of the three RMSE components">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="104" causality="output" variability="continuous" initial="calculated" description="Control energy since t = 0: sum of |tau' dq| per period (eq. 27)">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="Kp[1]" valueReference="105" causality="output" variability="continuous" initial="calculated" description="Proportional gain used for tau (ATJ adapts it; zero for SMC), x component">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="Kp[2]" valueReference="106" causality="output" variability="continuous" initial="calculated" description="Proportional gain used for tau (ATJ adapts it; zero for SMC), y component">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="Kp[3]" valueReference="107" causality="output" variability="continuous" initial="calculated" description="Proportional gain used for tau (ATJ adapts it; zero for SMC), z component">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="Kd[1]" valueReference="108" causality="output" variability="continuous" initial="calculated" description="Derivative gain used for tau (ATJ adapts it; zero for SMC), x component">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="Kd[2]" valueReference="109" causality="output" variability="continuous" initial="calculated" description="Derivative gain used for tau (ATJ adapts it; zero for SMC), y component">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="Kd[3]" valueReference="110" causality="output" variability="continuous" initial="calculated" description="Derivative gain used for tau (ATJ adapts it; zero for SMC), z component">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <ScalarVariable name="leg" valueReference="111" causality="parameter" variability="fixed" initial="exact" description="The leg whose iceoryx2 services to use: quadleg/&lt;leg&gt;/plant/* and quadleg/&lt;leg&gt;/telemetry">
      <String start="leg0"/>
    </ScalarVariable>
    <ScalarVariable name="telemetry" valueReference="112" causality="parameter" variability="fixed" initial="exact" description="Publish a telemetry sample every tick on quadleg/&lt;leg&gt;/telemetry (always on when plant = shm)">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="shm_timeout" valueReference="113" causality="parameter" variability="fixed" initial="exact" description="How long a step waits for the plant process before it fails (plant = shm)">
      <Real unit="s" displayUnit="ms" min="0" max="60" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="shm_spin" valueReference="114" causality="parameter" variability="fixed" initial="exact" description="How long a step busy-spins for the plant's answer before it blocks (plant = shm)">
      <Real unit="s" displayUnit="ms" min="0" max="1" start="0.0002"/>
    </ScalarVariable>
    <ScalarVariable name="max_step_ticks" valueReference="115" causality="parameter" variability="fixed" initial="exact" description="The most control periods one doStep may take; a longer step is an error, so every call returns in bounded time">
      <Integer min="1" max="1000000" start="100000"/>
    </ScalarVariable>
    <ScalarVariable name="telemetry_failures" valueReference="116" causality="output" variability="discrete" initial="calculated" description="Telemetry samples that could not be published since instantiation (the first failure is also logged as a warning)">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="io_delay" valueReference="117" causality="parameter" variability="fixed" initial="exact" description="Torque delay in control periods: 0 holds tau_k over [t_k, t_k+1]; 1 holds tau_k-1 there (zero over the first period), as a computation delay or a Jacobi co-simulation master does">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="overshoot[1]" valueReference="118" causality="output" variability="continuous" initial="calculated" description="Overshoot since t = 0: how far the foot passed the path on the side opposite its initial error, zero when it did not (docs/model.md §6), x component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="overshoot[2]" valueReference="119" causality="output" variability="continuous" initial="calculated" description="Overshoot since t = 0: how far the foot passed the path on the side opposite its initial error, zero when it did not (docs/model.md §6), y component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="overshoot[3]" valueReference="120" causality="output" variability="continuous" initial="calculated" description="Overshoot since t = 0: how far the foot passed the path on the side opposite its initial error, zero when it did not (docs/model.md §6), z component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="peak_torque[1]" valueReference="121" causality="output" variability="continuous" initial="calculated" description="Largest |tau| applied since t = 0 of joint 1">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="peak_torque[2]" valueReference="122" causality="output" variability="continuous" initial="calculated" description="Largest |tau| applied since t = 0 of joint 2">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="peak_torque[3]" valueReference="123" causality="output" variability="continuous" initial="calculated" description="Largest |tau| applied since t = 0 of joint 3">
      <Real unit="N.m"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="116"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="116"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
