<data>
  <behavior name="Work"><dependency>Done</dependency></behavior>
</data>
