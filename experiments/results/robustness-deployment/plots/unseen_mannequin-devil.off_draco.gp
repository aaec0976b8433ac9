set terminal png size 800,500 font ',11'
set output '/tmp/tmp.ZhKhv3Aeia/plots/unseen_mannequin-devil.off_draco.png'
set title 'BER against draco level: unseen/mannequin-devil.off'
set xlabel 'position quantization bits of Draco (encode and decode)'
set ylabel 'BER (mean over 20 trial(s))'
set yrange [0:0.6]
set grid
set key outside right
plot '/tmp/tmp.ZhKhv3Aeia/plots/unseen_mannequin-devil.off_draco.dat' index 0 with linespoints lw 2 title 'surface-private (geometric)', '/tmp/tmp.ZhKhv3Aeia/plots/unseen_mannequin-devil.off_draco.dat' index 1 with linespoints lw 2 title 'geodesic-robust (geometric)'
