<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tests/reference/opensim/id_setups.py (version 4.6-2026-06-22-85aaf64, build date 18:15:35 Jun 22 2026). -->
<OpenSimDocument Version="40000">
	<InverseDynamicsTool name="bodyframes">
		<results_directory>.</results_directory>
		<model_file>../../../../data/opensim_gait2354/subject01_simbody.osim</model_file>
		<time_range>0.45 1.5</time_range>
		<forces_to_exclude>Muscles</forces_to_exclude>
		<external_loads_file>bodyframes_loads.xml</external_loads_file>
		<coordinates_file>bodyframes_ik_rad.mot</coordinates_file>
		<lowpass_cutoff_frequency_for_coordinates>8</lowpass_cutoff_frequency_for_coordinates>
		<output_gen_force_file>bodyframes_opensim46.sto</output_gen_force_file>
	</InverseDynamicsTool>
</OpenSimDocument>
