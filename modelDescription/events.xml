<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="events" guid="{84e5b749-9211-549f-81cc-c4dc1f7bcc02}" description="Test-only Model Exchange FMU: a bouncing ball (state events), a stair (time events), apex step events and an optional terminate request" author="it2flc-delta project (test support)" version="0.1.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="events" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" completedIntegratorStepNotNeeded="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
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
    <ScalarVariable name="h" valueReference="0" description="height of the ball (continuous state)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="v" valueReference="1" description="velocity of the ball, upwards positive (continuous state)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="der(h)" valueReference="2" description="rate of the height" causality="local" variability="continuous">
      <Real unit="m/s" derivative="1"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="der(v)" valueReference="3" description="acceleration: -g in flight, 0 at rest" causality="local" variability="continuous">
      <Real unit="m/s2" derivative="2"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="bounces" valueReference="4" description="number of bounces so far (state events)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="bounce_time" valueReference="5" description="time of the last bounce as the importer located it (-1 before the first)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="bounce_speed" valueReference="6" description="upward velocity right after the last bounce (0 before the first)" causality="output" variability="discrete">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="stair" valueReference="7" description="the stair: k after the k-th time event at k * stair_period" causality="output" variability="discrete">
      <Real/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="stair_time" valueReference="8" description="time of the last stair event as the importer reached it (-1 before the first)" causality="output" variability="discrete">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="apexes" valueReference="9" description="step events handled: one per apex of the ball (v turned negative in a completed integrator step)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="h0" valueReference="10" description="initial height (&gt; 0), at rest" causality="parameter" variability="fixed">
      <Real unit="m" start="1"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="e" valueReference="11" description="coefficient of restitution, in (0, 1)" causality="parameter" variability="fixed">
      <Real unit="1" start="0.7"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="g" valueReference="12" description="gravity (&gt; 0)" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="v_min" valueReference="13" description="a bounce that leaves the ball slower than this makes it rest (h = v = 0, no more events)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="stair_period" valueReference="14" description="the stair steps up by 1 at every multiple of this (&gt; 0) after the start time" causality="parameter" variability="fixed">
      <Real unit="s" start="0.5"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="max_bounces" valueReference="15" description="at this bounce the FMU asks to terminate the simulation (0: never)" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="singular_at" valueReference="16" description="test of the importer&apos;s errors: when positive, der(v) gains 1 / (singular_at - time)^2, which no step size can follow near that time" causality="parameter" variability="fixed">
      <Real unit="s" start="-1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="endless_events" valueReference="17" description="test of the importer&apos;s errors: 1 makes every event iteration ask for another one" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4" dependencies=""/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1" dependencies="11"/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies="13"/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
