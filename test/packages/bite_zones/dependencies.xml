<data>
  <behavior name="Pick"><dependency>ZoneSearched</dependency></behavior>
  <behavior name="Guard"><dependency>ZonesSearched</dependency></behavior>
</data>
