<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by satisfice export, to btcpp: one tree per decision, which satisfice import reads back. -->
<root BTCPP_format="4" main_tree_to_execute="decide_on_room">
  <BehaviorTree ID="decide_on_room">
    <RetryUntilSuccessful num_attempts="16">
      <Sequence>
        <UpdateAlternatives component="keep" policy="taken" capacity="unlimited"/>
        <SubTree ID="take_the_best" slot="update_cues" component="take_the_best"/>
        <Assess component="all_cues"/>
        <Aggregate component="identity"/>
        <Order component="dominating" strict="false" policy="majority_rule"/>
        <Take component="eliminate_worst" n="all_tied" random_ties="false" force_take="true"/>
        <Accept component="size" relation="eq"/>
      </Sequence>
    </RetryUntilSuccessful>
  </BehaviorTree>
  <BehaviorTree ID="take_the_best">
    <RetryUntilSuccessful num_attempts="100">
      <Sequence>
        <UpdateAlternatives component="keep" policy="none" capacity="unlimited"/>
        <UpdateCues component="fetch" reuse="true" iter_add="unlimited"/>
        <Assess component="all_cues"/>
        <Aggregate component="identity"/>
        <Order component="lexicographic"/>
        <Take component="take_best" n="one" random_ties="true"/>
        <Accept component="satisficing"/>
      </Sequence>
    </RetryUntilSuccessful>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="UpdateAlternatives">
      <input_port name="component"/>
      <input_port name="policy"/>
      <input_port name="capacity"/>
    </Action>
    <SubTree ID="take_the_best">
      <input_port name="slot"/>
      <input_port name="component"/>
    </SubTree>
    <Action ID="Assess">
      <input_port name="component"/>
    </Action>
    <Action ID="Aggregate">
      <input_port name="component"/>
    </Action>
    <Action ID="Order">
      <input_port name="component"/>
      <input_port name="strict"/>
      <input_port name="policy"/>
    </Action>
    <Action ID="Take">
      <input_port name="component"/>
      <input_port name="n"/>
      <input_port name="random_ties"/>
      <input_port name="force_take"/>
    </Action>
    <Action ID="Accept">
      <input_port name="component"/>
      <input_port name="relation"/>
    </Action>
    <Action ID="UpdateCues">
      <input_port name="component"/>
      <input_port name="reuse"/>
      <input_port name="iter_add"/>
    </Action>
  </TreeNodesModel>
</root>
