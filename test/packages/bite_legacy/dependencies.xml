<data>
  <behavior name="Count"><dependency>Hello</dependency></behavior>
</data>
