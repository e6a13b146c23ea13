<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tests/reference/opensim/id_setups.py (version 4.6-2026-06-22-85aaf64, build date 18:15:35 Jun 22 2026). -->
<OpenSimDocument Version="40000">
	<InverseDynamicsTool name="exclude_all">
		<results_directory>.</results_directory>
		<model_file>../../../../data/opensim_gait2354/subject01_simbody.osim</model_file>
		<time_range>0.4 1.6</time_range>
		<forces_to_exclude>All</forces_to_exclude>
		<external_loads_file>../../../../data/opensim_gait2354/subject01_walk1_grf.xml</external_loads_file>
		<coordinates_file>../../../../data/opensim_gait2354/subject01_walk1_ik.mot</coordinates_file>
		<lowpass_cutoff_frequency_for_coordinates>6</lowpass_cutoff_frequency_for_coordinates>
		<output_gen_force_file>exclude_all_opensim46.sto</output_gen_force_file>
	</InverseDynamicsTool>
</OpenSimDocument>
