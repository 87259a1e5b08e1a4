<?xml version="1.0"?>
<!-- bench/plans/few.xml: only Watcher wants to hear of Sighting. -->
<data>
  <behavior name="Watcher">
    <dependency>Sighting</dependency>
  </behavior>
</data>
