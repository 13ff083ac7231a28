<!-- bad: the top element is not <robot>
     line: 4
     expect: the top element is <model> -->
<model name="r">
  <link name="a"/>
</model>
