set terminal png size 800,500 font ',11'
set output '/tmp/tmp.yxbiQMlNos/plots/pig.stl_noise.png'
set title 'BER against noise level: pig.stl'
set xlabel '% of the mean vertex-centroid distance (uniform)'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot '/tmp/tmp.yxbiQMlNos/plots/pig.stl_noise.dat' index 0 with linespoints lw 2 title 'surface-private (geometric)', '/tmp/tmp.yxbiQMlNos/plots/pig.stl_noise.dat' index 1 with linespoints lw 2 title 'surface-private (perceptual)'
