<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="delta_robot" guid="{97b89490-6de4-568f-8c44-a1a71581ff2f}" description="Delta parallel robot: Codourey&apos;s lumped-mass rigid-body dynamics with viscous and Coulomb friction (Lu &amp; Liu 2016, Eq. 1-7); joint torques in, joint angles, rates and platform position out" author="it2flc-delta project" version="0.1.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="delta_robot" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" completedIntegratorStepNotNeeded="true"/>
  <CoSimulation modelIdentifier="delta_robot" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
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
    <ScalarVariable name="tau_1" valueReference="0" description="joint torque 1 (joint side)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="tau_2" valueReference="1" description="joint torque 2 (joint side)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="tau_3" valueReference="2" description="joint torque 3 (joint side)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="q_1" valueReference="3" description="joint angle 1, below the base plane positive; Co-Simulation: plus q_noise sensor noise" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="q_2" valueReference="4" description="joint angle 2; Co-Simulation: plus q_noise sensor noise" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="q_3" valueReference="5" description="joint angle 3; Co-Simulation: plus q_noise sensor noise" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="qd_1" valueReference="6" description="joint rate 1; Co-Simulation: plus qd_noise sensor noise" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="qd_2" valueReference="7" description="joint rate 2; Co-Simulation: plus qd_noise sensor noise" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="qd_3" valueReference="8" description="joint rate 3; Co-Simulation: plus qd_noise sensor noise" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="x" valueReference="9" description="platform centre x (forward kinematics)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="y" valueReference="10" description="platform centre y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="z" valueReference="11" description="platform centre z (below the base: negative)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="der(q_1)" valueReference="12" description="joint rate (derivative of the joint angle)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="4"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="der(q_2)" valueReference="13" description="joint rate (derivative of the joint angle)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="5"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="der(q_3)" valueReference="14" description="joint rate (derivative of the joint angle)" causality="local" variability="continuous">
      <Real unit="rad/s" derivative="6"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="der(qd_1)" valueReference="15" description="joint acceleration from the forward dynamics (Eq. 1)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="7"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="der(qd_2)" valueReference="16" description="joint acceleration from the forward dynamics (Eq. 1)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="8"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="der(qd_3)" valueReference="17" description="joint acceleration from the forward dynamics (Eq. 1)" causality="local" variability="continuous">
      <Real unit="rad/s2" derivative="9"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="R_base" valueReference="18" description="base radius, centre to shoulder axis" causality="parameter" variability="fixed">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="r_platform" valueReference="19" description="platform radius, centre to rod joint" causality="parameter" variability="fixed">
      <Real unit="m" start="0.045"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="l_arm" valueReference="20" description="active arm length" causality="parameter" variability="fixed">
      <Real unit="m" start="0.35"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="l_rod" valueReference="21" description="passive rod length" causality="parameter" variability="fixed">
      <Real unit="m" start="0.75"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="m_arm" valueReference="22" description="one active arm" causality="parameter" variability="fixed">
      <Real unit="kg" start="0.8"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="l_arm_com" valueReference="23" description="arm centre of mass from the joint axis" causality="parameter" variability="fixed">
      <Real unit="m" start="0.15"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="I_arm" valueReference="24" description="arm about the joint axis" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.026"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="I_motor" valueReference="25" description="rotor and reducer reflected to the joint" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.036"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="m_rod" valueReference="26" description="one of the six rods" causality="parameter" variability="fixed">
      <Real unit="kg" start="0.1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="rod_lump_elbow" valueReference="27" description="share of each rod&apos;s mass lumped at the elbow" causality="parameter" variability="fixed">
      <Real unit="1" start="0.5"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="m_platform" valueReference="28" description="travelling plate and gripper" causality="parameter" variability="fixed">
      <Real unit="kg" start="0.5"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="m_payload" valueReference="29" description="payload" causality="parameter" variability="fixed">
      <Real unit="kg" start="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="Fv" valueReference="30" description="viscous friction per joint" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="0.25"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="Fc" valueReference="31" description="Coulomb friction per joint" causality="parameter" variability="fixed">
      <Real unit="N.m" start="0.45"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="eps_sgn" valueReference="32" description="width of the smoothed sign tanh(qd/eps_sgn); &lt;= 0: pure sign" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.01"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="g" valueReference="33" description="gravity, along -z" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="q0_1" valueReference="34" description="initial angle of joint 1 (default: IK of (0, 0, -0.6769))" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.3120666288116536"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="q0_2" valueReference="35" description="initial angle of joint 2" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.3120666288116536"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="q0_3" valueReference="36" description="initial angle of joint 3" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.3120666288116536"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="qd0_1" valueReference="37" description="initial rate of joint 1" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="qd0_2" valueReference="38" description="initial rate of joint 2" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="qd0_3" valueReference="39" description="initial rate of joint 3" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="h_max" valueReference="40" description="Co-Simulation: largest RK4 sub-step inside one communication step" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="q_min" valueReference="41" description="joint end stop: lower limit of every joint angle (-45 deg)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-0.7853981633974483"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="q_max" valueReference="42" description="joint end stop: upper limit of every joint angle (85 deg, arms hanging down)" causality="parameter" variability="fixed">
      <Real unit="rad" start="1.4835298641951802"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="k_stop" valueReference="43" description="joint end stop stiffness, acting only outside [q_min, q_max]" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="10000"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="d_stop" valueReference="44" description="joint end stop damping, acting only outside [q_min, q_max]" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="50"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="q_noise" valueReference="45" description="standard deviation of the Gaussian noise on the outputs q_i, drawn afresh at each Co-Simulation communication point; Model Exchange outputs stay noise-free; 0: none" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="qd_noise" valueReference="46" description="standard deviation of the Gaussian noise on the outputs qd_i, drawn afresh at each Co-Simulation communication point; Model Exchange outputs stay noise-free; 0: none" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="seed" valueReference="47" description="seed (&gt;= 0) of the sensor noise generator (xoshiro256**), applied at fmi2ExitInitializationMode" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies="4 5 6"/>
      <Unknown index="11" dependencies="4 5 6"/>
      <Unknown index="12" dependencies="4 5 6"/>
    </Outputs>
    <Derivatives>
      <Unknown index="13" dependencies="7"/>
      <Unknown index="14" dependencies="8"/>
      <Unknown index="15" dependencies="9"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="35 46 48"/>
      <Unknown index="5" dependencies="36 46 48"/>
      <Unknown index="6" dependencies="37 46 48"/>
      <Unknown index="7" dependencies="38 47 48"/>
      <Unknown index="8" dependencies="39 47 48"/>
      <Unknown index="9" dependencies="40 47 48"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13" dependencies="38"/>
      <Unknown index="14" dependencies="39"/>
      <Unknown index="15" dependencies="40"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
