<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="delta_trajectory" guid="{889eefb5-0145-526e-9d04-fbb868a720c7}" description="Reference of the Delta robot: the desired platform path (Lu &amp; Liu 2016, Eq. 16) and its joint reference, q_ref by closed-form inverse kinematics (elbow out) and qd_ref = J^-1 Xdot, exact at every communication point" author="it2flc-delta project" version="0.1.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="delta_trajectory" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State changes of the instance"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logStatusWarning" description="Reasons for fmi2Warning"/>
    <Category name="logStatusDiscard" description="Reasons for fmi2Discard"/>
    <Category name="logStatusError" description="Reasons for fmi2Error"/>
    <Category name="logStatusFatal" description="Reasons for fmi2Fatal"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="q_ref_1" valueReference="0" description="reference angle of joint 1, IK of the desired platform position" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="q_ref_2" valueReference="1" description="reference angle of joint 2" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q_ref_3" valueReference="2" description="reference angle of joint 3" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="qd_ref_1" valueReference="3" description="reference rate of joint 1, J^-1 Xdot" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="qd_ref_2" valueReference="4" description="reference rate of joint 2" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="qd_ref_3" valueReference="5" description="reference rate of joint 3" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="x_ref" valueReference="6" description="desired platform x: 0.1 cos(pi/2 t + pi) + 0.1 (Eq. 16)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="y_ref" valueReference="7" description="desired platform y: 0.1 sin(pi/2 t + pi)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="z_ref" valueReference="8" description="desired platform z: -0.025 sin(2 pi t) - 0.6769" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="R_base" valueReference="9" description="base radius the reference is inverted for, centre to shoulder axis" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="r_platform" valueReference="10" description="platform radius the reference is inverted for" causality="parameter" variability="fixed">
      <Real unit="m" start="0.045"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="l_arm" valueReference="11" description="active arm length the reference is inverted for" causality="parameter" variability="fixed">
      <Real unit="m" start="0.35"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="l_rod" valueReference="12" description="passive rod length the reference is inverted for" causality="parameter" variability="fixed">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="10 11 12 13"/>
      <Unknown index="2" dependencies="10 11 12 13"/>
      <Unknown index="3" dependencies="10 11 12 13"/>
      <Unknown index="4" dependencies="10 11 12 13"/>
      <Unknown index="5" dependencies="10 11 12 13"/>
      <Unknown index="6" dependencies="10 11 12 13"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
