<?xml version="1.0" encoding="UTF-8" ?>
<!-- aftc QoS profiles, one host (loopback only): the default deployment and the tests' profile.
     Loaded by every aftc process (--qos FILE). Code uses these profiles as they are; the only
     value it fills in is the deadline of periodic topics, derived from the loop rate, and only
     where a profile leaves it unset (each process logs the deadlines it uses). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Samples to a reader of the same participant go straight from writer to reader, without the
       transport (FULL, the Fast DDS default, written out here; OFF sends them over the transport).
       Between the nodes of one aftc-node process the runner hands samples over itself. -->
  <library_settings>
    <intraprocess_delivery>FULL</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>aftc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="aftc_participant">
      <rtps>
        <!-- send buffers may grow: with a fixed pool, 2.9.1 can deadlock at shutdown when several
             threads (listeners writing, discovery) wait for a buffer at once (seen here) -->
        <allocation>
          <send_buffers><preallocated_number>8</preallocated_number><dynamic>true</dynamic></send_buffers>
        </allocation>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>aftc_udp_loopback</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <!-- a dead participant is dropped after 5 s (default 20 s). aftc detects a lost
                 component by its health and samples, not by this lease. Not shorter: a process
                 stalled for about the lease (a loaded machine, a debugger) is dropped by its peers
                 while it still holds them, and Fast DDS 2.9.1 then never matches their endpoints
                 again (measured: a controller frozen 1.1 s under load with a 1 s lease was never
                 followed again by the plant; docs/architecture.md) -->
            <leaseDuration><sec>5</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- sensor samples, force commands, fault estimates: deadline derived from the loop rate (3 periods, >= 3 ms) because none is set here -->
    <data_writer profile_name="periodic_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- plant truth for recording, in batches (up to 32 steps a message; about 10 at 1 kHz in real
         time, 32 in lockstep): 256 batches kept, 2.5 s of real time, so that a busy recorder loses
         nothing. The limits say so too (Fast DDS's default, 400 samples a vehicle, would cut the depth
         where a history is deeper). A lockstep plant waits for the recorder. -->
    <data_writer profile_name="truth_batch_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos><max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- fault commands: a restarted plant receives the last 64 events (the current fault state) -->
    <data_writer profile_name="fault_command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- mode and run control: the latest command per vehicle, also for late joiners -->
    <data_writer profile_name="state_command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- component health at 10 Hz; its 500 ms deadline (per component instance) is the crash detector -->
    <data_writer profile_name="health_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <!-- one instance per vehicle on the domain (up to 256; Fast DDS keeps 10 by default) -->
    <data_reader profile_name="periodic_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos><max_samples>4096</max_samples><max_instances>256</max_instances><max_samples_per_instance>16</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="truth_batch_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos><max_samples>4096</max_samples><max_instances>16</max_instances><max_samples_per_instance>256</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- the dashboard's view of the truth: best effort, shallow. The plant's writer never resends or
         waits for it, and the dashboard takes only the newest batches it plots -->
    <data_reader profile_name="dashboard_truth_batch_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="fault_command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_reader profile_name="state_command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- one instance per component of every vehicle on the domain (Fast DDS keeps 10 by default:
         a fleet of 3 vehicles with their supervisors already has 12) -->
    <data_reader profile_name="health_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><max_samples>1024</max_samples><max_instances>1024</max_instances><max_samples_per_instance>1</max_samples_per_instance></resourceLimitsQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>500000000</nanosec></period></deadline>
      </qos>
    </data_reader>
  </profiles>
</dds>
