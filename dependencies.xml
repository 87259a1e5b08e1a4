<?xml version="1.0"?>
<!-- Which keys each behaviour wants to hear about when another robot updates them. -->
<data>
  <behavior name="Initialize">
    <dependency>ReachedDestination</dependency>
  </behavior>
  <behavior name="Patrol">
    <dependency>EnemyFound</dependency>
  </behavior>
  <behavior name="Attack">
    <dependency>OddNumberOfEnemiesDestroyed</dependency>
  </behavior>
</data>
