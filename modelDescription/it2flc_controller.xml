<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="it2flc_controller" guid="{146bbb4b-3535-5d51-a745-8f3c858c73be}" description="PID-type interval type-2 fuzzy logic controller for the three joints of a Delta robot (Lu &amp; Liu 2016), sampled with zero-order hold; plain PID mode" author="it2flc-delta project" version="0.1.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="it2flc_controller" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="1/rad">
      <BaseUnit rad="-1"/>
    </Unit>
    <Unit name="s/rad">
      <BaseUnit s="1" rad="-1"/>
    </Unit>
    <Unit name="N.m/(rad.s)">
      <BaseUnit kg="1" m="2" s="-3" rad="-1"/>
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
    <ScalarVariable name="q_ref_1" valueReference="0" description="desired angle of joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="q_ref_2" valueReference="1" description="desired angle of joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q_ref_3" valueReference="2" description="desired angle of joint 3" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="qd_ref_1" valueReference="3" description="desired rate of joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="qd_ref_2" valueReference="4" description="desired rate of joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="qd_ref_3" valueReference="5" description="desired rate of joint 3" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="q_1" valueReference="6" description="measured angle of joint 1" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="q_2" valueReference="7" description="measured angle of joint 2" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="q_3" valueReference="8" description="measured angle of joint 3" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="qd_1" valueReference="9" description="measured rate of joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="qd_2" valueReference="10" description="measured rate of joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="qd_3" valueReference="11" description="measured rate of joint 3" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="tau_1" valueReference="12" description="joint torque command 1, held over the step" causality="output" variability="discrete">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="tau_2" valueReference="13" description="joint torque command 2, held over the step" causality="output" variability="discrete">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="tau_3" valueReference="14" description="joint torque command 3, held over the step" causality="output" variability="discrete">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="U_1" valueReference="15" description="fuzzy core output of joint 1 (Eq. 15), 0 in PID mode" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="U_2" valueReference="16" description="fuzzy core output of joint 2 (Eq. 15), 0 in PID mode" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="U_3" valueReference="17" description="fuzzy core output of joint 3 (Eq. 15), 0 in PID mode" causality="output" variability="discrete">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="mode" valueReference="18" description="0: PID-type IT2 fuzzy controller, 1: plain PID" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="alpha" valueReference="19" description="blurring degree of the input sets, in [0, 1] (0: type-1)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.5"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="Ku" valueReference="20" description="output scaling factor" causality="parameter" variability="tunable">
      <Real unit="N.m" start="44"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="Kp" valueReference="21" description="error scaling factor, E = clamp(Kp e)" causality="parameter" variability="tunable">
      <Real unit="1/rad" start="10.2423"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="Kd" valueReference="22" description="error-rate scaling factor, Ed = clamp(Kd ed)" causality="parameter" variability="tunable">
      <Real unit="s/rad" start="0.2419"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="Ki" valueReference="23" description="integral gain on U" causality="parameter" variability="tunable">
      <Real unit="1/s" start="0.344"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="Ka" valueReference="24" description="proportional gain on U" causality="parameter" variability="tunable">
      <Real unit="1" start="0.7715"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="c_1" valueReference="25" description="centre of output set Y1" causality="parameter" variability="fixed">
      <Real unit="1" start="-1"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="c_2" valueReference="26" description="centre of output set Y2" causality="parameter" variability="fixed">
      <Real unit="1" start="-0.3333333333333333"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="c_3" valueReference="27" description="centre of output set Y3" causality="parameter" variability="fixed">
      <Real unit="1" start="0.3333333333333333"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="c_4" valueReference="28" description="centre of output set Y4" causality="parameter" variability="fixed">
      <Real unit="1" start="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="type_reducer" valueReference="29" description="type reducer: 0 Karnik-Mendel, 1 enhanced KM, 2 EIASC, 3 Nie-Tan" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="tau_max" valueReference="30" description="torque limit, |tau| &lt;= tau_max" causality="parameter" variability="tunable">
      <Real unit="N.m" start="100"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="pid_Kp" valueReference="31" description="PID mode: proportional gain" causality="parameter" variability="tunable">
      <Real unit="N.m/rad" start="2000"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="pid_Ki" valueReference="32" description="PID mode: integral gain" causality="parameter" variability="tunable">
      <Real unit="N.m/(rad.s)" start="0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="pid_Kd" valueReference="33" description="PID mode: derivative gain" causality="parameter" variability="tunable">
      <Real unit="N.m.s/rad" start="60"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
