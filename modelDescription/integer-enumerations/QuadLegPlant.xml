<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuadLegPlant" guid="{cf29a474-1464-561c-ae94-dd7d43e96ffd}" description="The 3-DOF quadruped leg of Shojaei, Rahmanei and Sadati: rigid-body dynamics integrated by RK4 under a held joint torque" version="0.1.0" generationTool="quadleg 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="QuadLegPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="tau[1]" valueReference="1" causality="input" variability="continuous" description="Torque of joint 1, held over the next communication step">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="2" causality="input" variability="continuous" description="Torque of joint 2, held over the next communication step">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="3" causality="input" variability="continuous" description="Torque of joint 3, held over the next communication step">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="4" causality="output" variability="continuous" initial="calculated" description="Angle at the current communication point, joint 1">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="5" causality="output" variability="continuous" initial="calculated" description="Angle at the current communication point, joint 2">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="6" causality="output" variability="continuous" initial="calculated" description="Angle at the current communication point, joint 3">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="qd[1]" valueReference="7" causality="output" variability="continuous" initial="calculated" description="Angular velocity at the current communication point, joint 1">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[2]" valueReference="8" causality="output" variability="continuous" initial="calculated" description="Angular velocity at the current communication point, joint 2">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="qd[3]" valueReference="9" causality="output" variability="continuous" initial="calculated" description="Angular velocity at the current communication point, joint 3">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="10" causality="output" variability="continuous" initial="calculated" description="Foot position FK(q), x component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Foot position FK(q), y component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="12" causality="output" variability="continuous" initial="calculated" description="Foot position FK(q), z component">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="control_period" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Control period T: the controller runs every T with zero-order hold">
      <Real unit="s" displayUnit="ms" min="0.00001" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="plant_substeps" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="RK4 substeps of the embedded plant per control period">
      <Integer min="1" max="100" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="mass_uncertainty" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Mass uncertainty u: the embedded plant's masses and inertias are nominal x (1 + u); SMC keeps the nominal model">
      <Real unit="1" displayUnit="%" min="-1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="deviation[1]" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Initial foot deviation from the path start, p(0) = p_start + deviation, x component">
      <Real unit="m" displayUnit="mm" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="deviation[2]" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Initial foot deviation from the path start, p(0) = p_start + deviation, y component">
      <Real unit="m" displayUnit="mm" start="0.004"/>
    </ScalarVariable>
    <ScalarVariable name="deviation[3]" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="Initial foot deviation from the path start, p(0) = p_start + deviation, z component">
      <Real unit="m" displayUnit="mm" start="-0.012"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[1]" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration in the base frame (x points up), x component">
      <Real unit="m/s2" start="-9.81"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[2]" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration in the base frame (x points up), y component">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[3]" valueReference="21" causality="parameter" variability="fixed" initial="exact" description="Gravitational acceleration in the base frame (x points up), z component">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="leg.mass[1]" valueReference="22" causality="parameter" variability="fixed" initial="exact" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), link 1">
      <Real unit="kg" displayUnit="g" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="leg.mass[2]" valueReference="23" causality="parameter" variability="fixed" initial="exact" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), link 2">
      <Real unit="kg" displayUnit="g" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="leg.mass[3]" valueReference="24" causality="parameter" variability="fixed" initial="exact" description="Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty), link 3">
      <Real unit="kg" displayUnit="g" min="0" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="leg.length[1]" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Length of the link, link 1">
      <Real unit="m" displayUnit="mm" min="0" start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="leg.length[2]" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Length of the link, link 2">
      <Real unit="m" displayUnit="mm" min="0" start="0.36"/>
    </ScalarVariable>
    <ScalarVariable name="leg.length[3]" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Length of the link, link 3">
      <Real unit="m" displayUnit="mm" min="0" start="0.36"/>
    </ScalarVariable>
    <ScalarVariable name="leg.com[1]" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Distance from the link's joint to its centre of mass, link 1">
      <Real unit="m" displayUnit="mm" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="leg.com[2]" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Distance from the link's joint to its centre of mass, link 2">
      <Real unit="m" displayUnit="mm" min="0" start="0.18"/>
    </ScalarVariable>
    <ScalarVariable name="leg.com[3]" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Distance from the link's joint to its centre of mass, link 3">
      <Real unit="m" displayUnit="mm" min="0" start="0.175"/>
    </ScalarVariable>
    <ScalarVariable name="leg.inertia[1]" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Transverse inertia of the link about its centre of mass (nominal), link 1">
      <Real unit="kg.m2" min="0" start="0.00012"/>
    </ScalarVariable>
    <ScalarVariable name="leg.inertia[2]" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Transverse inertia of the link about its centre of mass (nominal), link 2">
      <Real unit="kg.m2" min="0" start="0.00324"/>
    </ScalarVariable>
    <ScalarVariable name="leg.inertia[3]" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Transverse inertia of the link about its centre of mass (nominal), link 3">
      <Real unit="kg.m2" min="0" start="0.00162"/>
    </ScalarVariable>
    <ScalarVariable name="path.start[1]" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="Desired foot position at t = 0, x component">
      <Real unit="m" displayUnit="mm" start="-0.65"/>
    </ScalarVariable>
    <ScalarVariable name="path.start[2]" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Desired foot position at t = 0, y component">
      <Real unit="m" displayUnit="mm" start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="path.start[3]" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="Desired foot position at t = 0, z component">
      <Real unit="m" displayUnit="mm" start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="max_step_ticks" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="The most control periods one doStep may take; a longer step is an error, so every call returns in bounded time">
      <Integer min="1" max="1000000" start="100000"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
