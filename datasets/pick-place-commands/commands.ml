& G F & S N_red G ! binned_red
& G F & S N_red G ! binned_red
& G F & S N_green G ! binned_green
& G F & S N_blue G ! binned_blue
& G F & S N_yellow G ! binned_yellow
& G F & S N_red G ! binned_red
& G F & S N_blue G ! binned_blue
& G F & S N_yellow G ! binned_yellow
& G F & S N_green G ! binned_green
& G F & S N_blue G ! binned_blue
& G F & S N_red G ! binned_red
& G F & S N_green G ! binned_green
& G F & S N_yellow G ! binned_yellow
& G F & S N_blue G ! binned_blue
& G F & S N_red G ! binned_red
& G F & S N_yellow G ! binned_yellow
& G F & S N_green G ! binned_green
& G F & S N_blue G ! binned_blue
& G F & S N_red G ! binned_red
& G F & S N_yellow G ! binned_yellow
& G F & S N_green G ! binned_green
& G F & S N_blue G ! binned_blue
& G F & S N_red G ! binned_red
& G F & S N_yellow G ! binned_yellow
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G F & S A
G ! binned_red
G ! binned_blue
G ! binned_green
G ! binned_yellow
G ! binned_red
G ! binned_blue
G ! binned_yellow
G ! binned_green
G ! binned_blue
G ! binned_red
G F S
G F S
G F S
G F S
G F S
G F S
G F S
G F S
G & U S ! A F A
G & U S ! A F A
G & U S ! A F A
G & U S ! A F A
G & U S ! A F A
G & U S ! A F A
G & U S ! A F A
G & U S ! A F A
