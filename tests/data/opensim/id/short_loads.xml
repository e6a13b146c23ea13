<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tests/reference/opensim/id_setups.py (version 4.6-2026-06-22-85aaf64, build date 18:15:35 Jun 22 2026). -->
<OpenSimDocument Version="40000">
	<ExternalLoads name="short">
		<objects>
			<ExternalForce name="hand">
				<applied_to_body>torso</applied_to_body>
				<force_expressed_in_body>ground</force_expressed_in_body>
				<point_expressed_in_body>torso</point_expressed_in_body>
				<force_identifier>hand_force_v</force_identifier>
				<point_identifier>hand_force_p</point_identifier>
				<torque_identifier>hand_torque_</torque_identifier>
			</ExternalForce>
			<ExternalForce name="origin_push">
				<applied_to_body>femur_l</applied_to_body>
				<force_expressed_in_body>femur_l</force_expressed_in_body>
				<point_expressed_in_body>ground</point_expressed_in_body>
				<force_identifier>brace_force_v</force_identifier>
				<point_identifier></point_identifier>
				<torque_identifier></torque_identifier>
			</ExternalForce>
		</objects>
		<groups />
		<datafile>short_loads.mot</datafile>
	</ExternalLoads>
</OpenSimDocument>
