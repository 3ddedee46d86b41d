<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="QuadLegPlant" instantiationToken="{b8fc1e07-8078-5c43-a43d-6bb54aa809c0}" description="The 3-DOF quadruped leg of Shojaei, Rahmanei and Sadati: rigid-body dynamics integrated by RK4 under a held joint torque" version="0.1.0" generationTool="quadleg 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="QuadLegPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
  <LogCategories>
    <Category name="logStatusError" description="Errors: bad arguments, illegal call sequences, failed steps. Always logged."/>
    <Category name="logStatusWarning" description="Warnings and discards. Always logged."/>
    <Category name="logCalls" description="Every FMI call, when debug logging is on."/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="tau" valueReference="1" description="Joint torques, held over the next communication step" causality="input" variability="continuous" unit="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="2" description="Angle at the current communication point" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="3" description="Angular velocity at the current communication point" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p" valueReference="4" description="Foot position FK(q)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="control_period" valueReference="5" description="Control period T: the controller runs every T with zero-order hold" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0.00001" max="1" start="0.001"/>
    <Int32 name="plant_substeps" valueReference="6" description="RK4 substeps of the embedded plant per control period" causality="parameter" variability="fixed" initial="exact" min="1" max="100" start="10"/>
    <Float64 name="mass_uncertainty" valueReference="7" description="Mass uncertainty u: the embedded plant's masses and inertias are nominal x (1 + u); SMC keeps the nominal model" causality="parameter" variability="fixed" initial="exact" unit="1" displayUnit="%" min="-1" start="0"/>
    <Float64 name="deviation" valueReference="8" description="Initial foot deviation from the path start, p(0) = p_start + deviation" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.02 0.004 -0.012">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="gravity" valueReference="9" description="Gravitational acceleration in the base frame (x points up)" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="-9.81 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.mass" valueReference="10" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), per link" causality="parameter" variability="fixed" initial="exact" unit="kg" displayUnit="g" min="0" start="0.1 0.3 0.15">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.length" valueReference="11" description="Length of the link, per link" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.12 0.36 0.36">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.com" valueReference="12" description="Distance from the link's joint to its centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.06 0.18 0.175">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="leg.inertia" valueReference="13" description="Transverse inertia of the link about its centre of mass (nominal), per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" start="0.00012 0.00324 0.00162">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path.start" valueReference="14" description="Desired foot position at t = 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="-0.65 0.12 -0.1">
      <Dimension start="3"/>
    </Float64>
    <Int32 name="max_step_ticks" valueReference="15" description="The most control periods one doStep may take; a longer step is an error, so every call returns in bounded time" causality="parameter" variability="fixed" initial="exact" min="1" max="1000000" start="100000"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2"/>
    <Output valueReference="3"/>
    <Output valueReference="4"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
  </ModelStructure>
</fmiModelDescription>
