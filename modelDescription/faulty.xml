<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="faulty" guid="{47b09a9f-3c85-5592-956f-0c42c68984ca}" description="Test-only pass-through y = u that returns fmi2Error or fmi2Discard, outputs NaN, sleeps, aborts or segfaults at a chosen step" author="it2flc-delta project (test support)" version="0.1.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="faulty" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <ScalarVariable name="u" valueReference="0" description="the value passed through" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y" valueReference="1" description="y = u (direct feedthrough), until the fault" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="fault" valueReference="2" description="the fault: 0 none, 1 fmi2Error, 2 fmi2Discard, 3 NaN output, 4 sleep, 5 abort, 6 segfault" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="fault_step" valueReference="3" description="the first communication step (0-based doStep count) at which the fault may fire" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="threshold" valueReference="4" description="the fault fires only at a step whose input |u| is at least this" causality="parameter" variability="fixed">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="sleep_seconds" valueReference="5" description="how long fault 4 sleeps in fmi2DoStep" causality="parameter" variability="fixed">
      <Real unit="s" start="60"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
